//! The experiments table as text: ours beside the paper's.

use super::{Figures, Row};

/// One line per row, aligned.
pub fn render(rows: &[Row]) -> String {
    let mut out = String::from(
        "experiment direction method        runs |     X_e mm     Y_e mm   % dist |  paper X_e  paper Y_e  paper %\n",
    );
    let mut ramp_header = false;
    for r in rows {
        let dir = r.direction.unwrap_or("-");
        let head = format!("{:10} {:9} {:13} {:5}", r.experiment, dir, r.method, r.runs);
        match (r.figures, r.paper) {
            (
                Figures::Position {
                    x_e_mm,
                    y_e_mm,
                    pct_of_distance,
                },
                paper,
            ) => {
                let ours = format!("{x_e_mm:10.1} {y_e_mm:10.1} {pct_of_distance:8.3}");
                let theirs = match paper {
                    Some(Figures::Position {
                        x_e_mm,
                        y_e_mm,
                        pct_of_distance,
                    }) => {
                        format!("{x_e_mm:10.0} {y_e_mm:10.0} {pct_of_distance:8.2}")
                    }
                    _ => format!("{:>10} {:>10} {:>8}", "-", "-", "-"),
                };
                out.push_str(&format!("{head} | {ours} | {theirs}\n"));
            }
            (Figures::Ramp { error_deg }, paper) => {
                if !ramp_header {
                    out.push_str("\nexperiment direction method        runs |  E(beta) deg | paper E deg (all inclinations)\n");
                    ramp_header = true;
                }
                let theirs = match paper {
                    Some(Figures::Ramp { error_deg }) => format!("{error_deg:.1}"),
                    _ => "-".to_string(),
                };
                out.push_str(&format!("{head} | {error_deg:12.3} | {theirs}\n"));
            }
        }
    }
    out
}
