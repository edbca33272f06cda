"""Random FLL engines with the tables pyfuzzylite 8.0.6 computes for them.

Usage: random_engines.py N SEED OUT_DIR

Writes OUT_DIR/eSEED_K.fll and OUT_DIR/eSEED_K.fld for K = 0..N-1, in the
layout of tools/fixtures/make_fixtures.py: a header of the input then the
output names, one row per evaluation, space-separated, every value as
Python's repr (which reads back to the same double), `nan` for NaN. The
rows are evaluated in order on one engine, so `lock-previous` sees the row
before, as `flexnav conformance` replays them.

Each engine is drawn from its own generator (seeded by SEED and K), so one
engine can be regenerated alone. Breakpoints sit on a lattice of an eighth
of the range, and so do most inputs, so inputs fall exactly on breakpoints
and range ends; inputs outside the range and NaN are added too. An engine
pyfuzzylite refuses to load or evaluate is written nowhere and named in
OUT_DIR/pyfuzzylite-refused.txt with its reason (the generator is meant to
write valid models only; that file says where it did not).
"""

import itertools
import math
import pathlib
import random
import re
import sys
import warnings

import fuzzylite as fl
import numpy as np

TNORMS = [
    "Minimum",
    "AlgebraicProduct",
    "BoundedDifference",
    "DrasticProduct",
    "EinsteinProduct",
    "HamacherProduct",
    "NilpotentMinimum",
]
SNORMS = [
    "Maximum",
    "AlgebraicSum",
    "BoundedSum",
    "DrasticSum",
    "EinsteinSum",
    "HamacherSum",
    "NilpotentMaximum",
    "NormalizedSum",
    "UnboundedSum",
]
INTEGRALS = ["Centroid", "Bisector", "SmallestOfMaximum", "LargestOfMaximum", "MeanOfMaximum"]
HEDGES = ["not", "very", "somewhat", "seldom", "extremely"]
SHAPES = [
    "Triangle",
    "Trapezoid",
    "Rectangle",
    "Ramp",
    "Bell",
    "Gaussian",
    "GaussianProduct",
    "PiShape",
    "SShape",
    "ZShape",
    "Sigmoid",
    "SigmoidDifference",
    "SigmoidProduct",
    "Spike",
    "Cosine",
    "Concave",
    "Discrete",
    "Binary",
    "Arc",
    "SemiEllipse",
    "Function",
]
MONOTONIC = ["Ramp", "Sigmoid", "SShape", "ZShape", "Concave"]
UNARY = ["sin", "cos", "exp", "fabs", "abs", "sqrt", "floor", "ceil", "round", "tanh", "atan", "log1p"]
BINARY_FN = ["min", "max", "pow", "atan2", "fmod", "gt", "ge", "lt", "le", "eq", "neq"]


# pyfuzzylite's formula syntax beyond the common one: unary `~`, `.-`,
# `!`, `**`, logical `and`, and the constant `pi`.
EXOTIC = re.compile(r"~|\.-|!|\*\*| and |\bpi\b")


def num(x):
    """A number as FLL text: integers without a point, others as repr."""
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if float(x).is_integer() and abs(x) < 1e15:
        return str(int(x))
    return repr(float(x))


def lit(x):
    """A number inside a formula: pyfuzzylite's `-` is binary only, so a
    negative literal is written as a difference."""
    return num(x) if x >= 0 else f"(0 - {num(-x)})"


class Gen:
    """One random engine: its FLL text and the inputs to evaluate it on."""

    def __init__(self, rng):
        self.r = rng
        # A fifth of the engines may have degenerate terms (zero widths,
        # unordered breakpoints, points at infinity, odd heights).
        self.degenerate = rng.random() < 0.2

    def chance(self, p):
        return self.r.random() < p

    # ---- numbers -------------------------------------------------------

    def lattice(self, lo, hi, j):
        return lo + (hi - lo) * j / 8.0

    def points(self, lo, hi, k, spread=(0, 8)):
        """k sorted lattice points (repeats allowed only when degenerate)."""
        a, b = spread
        if self.degenerate and self.chance(0.3):
            js = sorted(self.r.randint(a - 1, b + 1) for _ in range(k))
        else:
            pool = list(range(a - 1, b + 2))
            js = sorted(self.r.sample(pool, k))
        return [self.lattice(lo, hi, j) for j in js]

    def width(self, lo, hi):
        if self.degenerate and self.chance(0.15):
            return 0.0
        return (hi - lo) * self.r.choice([0.05, 0.1, 0.125, 0.25, 0.3, 0.5, 1.0])

    def height(self):
        if self.chance(0.8):
            return []
        if self.degenerate and self.chance(0.3):
            return [self.r.choice([0.0, 1.5, -0.5])]
        return [self.r.choice([0.25, 0.5, 0.75, 0.9, 1.0])]

    def slope(self, lo, hi):
        s = self.r.choice([0.5, 1, 2, 4, 8, 16, 40]) * 8.0 / (hi - lo)
        return s if self.chance(0.5) else -s

    # ---- terms ---------------------------------------------------------

    def shape(self, kind, lo, hi, var_names, own):
        """Parameters (as text) of a term of type `kind` over [lo, hi]."""
        r = self.r
        c = lambda: self.lattice(lo, hi, r.randint(-1, 9))
        h = self.height()
        if kind == "Triangle":
            p = self.points(lo, hi, 3)
            if self.chance(0.15):
                p[0] = p[1] if self.chance(0.5) else p[0]
                p[2] = p[1] if self.chance(0.5) else p[2]
            if self.degenerate and self.chance(0.2):
                p = [-math.inf, p[1], p[2]] if self.chance(0.5) else [p[0], p[1], math.inf]
        elif kind == "Trapezoid":
            p = self.points(lo, hi, 4)
            if self.chance(0.2):
                p = [p[0], p[0], p[2], p[3]] if self.chance(0.5) else [p[0], p[1], p[3], p[3]]
            if self.degenerate and self.chance(0.2):
                p = [-math.inf, -math.inf, p[2], p[3]] if self.chance(0.5) else [p[0], p[1], math.inf, math.inf]
        elif kind in ("Rectangle", "SShape", "ZShape", "SemiEllipse"):
            p = self.points(lo, hi, 2)
        elif kind in ("Ramp", "Concave", "Arc"):
            p = self.points(lo, hi, 2)
            if self.chance(0.5):
                p.reverse()
        elif kind == "Bell":
            p = [c(), self.width(lo, hi), r.choice([0.5, 1, 2, 3, 5])]
        elif kind in ("Gaussian", "Spike", "Cosine"):
            p = [c(), self.width(lo, hi)]
        elif kind == "GaussianProduct":
            m = self.points(lo, hi, 2)
            p = [m[0], self.width(lo, hi), m[1], self.width(lo, hi)]
        elif kind == "PiShape":
            p = self.points(lo, hi, 4)
        elif kind == "Sigmoid":
            p = [c(), self.slope(lo, hi)]
        elif kind in ("SigmoidDifference", "SigmoidProduct"):
            m = self.points(lo, hi, 2)
            s = abs(self.slope(lo, hi))
            p = [m[0], s, -s if kind == "SigmoidProduct" else s, m[1]]
            if self.chance(0.3):
                p[2] = abs(self.slope(lo, hi)) * r.choice([1, -1])
        elif kind == "Binary":
            p = [c(), r.choice([math.inf, -math.inf, lo - 1, hi + 1])]
        elif kind == "Discrete":
            k = r.randint(2, 5)
            xs = self.points(lo, hi, k)
            if self.degenerate and self.chance(0.2):
                r.shuffle(xs)
            ys = [r.choice([0, 0.25, 0.5, 0.75, 1]) for _ in xs]
            p = [v for xy in zip(xs, ys) for v in xy]
        elif kind == "Function":
            return self.membership_formula(lo, hi, var_names, own)
        else:
            raise ValueError(kind)
        return " ".join(num(v) for v in p + h)

    def membership_formula(self, lo, hi, var_names, own):
        """A formula in x (and sometimes other variables) mostly within [0, 1].

        An output's terms (var_names empty) are sampled by pyfuzzylite on a
        vector, where its `min` and `max` (Python's builtins) fail: they
        are left to inputs."""
        r = self.r
        m = lit(self.lattice(lo, hi, r.randint(0, 8)))
        w = lit((hi - lo) / r.choice([2, 4, 8]))
        lo_, span = lit(lo), lit(hi - lo)
        forms = [
            f"exp(0 - ((x - {m}) / {w}) ^ 2)",
            f"0.5 + 0.5 * cos((x - {m}) / {w})",
            f"max(0, 1 - fabs(x - {m}) / {w})",
            f"min(1, max(0, (x - {lo_}) / {span}))",
            f"1 / (1 + ((x - {m}) / {w}) ^ 2)",
            f"ge(x, {m})",
            f"lt(x, {m}) * 0.5 + 0.25",
            f"(x - {lo_}) / {span} * ((x - {lo_}) / {span})",
            f"1 - (x - {m}) ** 2 / {lit((hi - lo) ** 2)}",
            f"fmod(fabs(x), {w}) / {w}",
            f"0.5 * sin(x) ^ 2 + 0.25",
            f"sqrt(fabs(x - {m})) / {lit(math.sqrt(hi - lo))}",
            f"tanh(x - {m}) * 0.5 + 0.5",
            f"round(x / {w}) % 2",
            f"exp(.-((x - {m}) / {w}) ^ 2)",
            f"exp(~fabs(x - {m}) / {w})",
            f"!lt(x, {m}) * 0.5 + 0.25",
            f"ge(x, {m}) and le(x, {w})",
            f"0.5 + 0.5 * sin(x * pi / {w})",
        ]
        if not var_names:
            forms = [f for f in forms if "min(" not in f and "max(" not in f]
        if self.chance(0.7):
            forms = [f for f in forms if not EXOTIC.search(f)]
        others = [n for n in var_names if n != own]
        if others and self.chance(0.15):
            o = r.choice(others)
            forms.append(f"min(1, fabs(x - {o}) / {w})")
            forms.append(f"max(fabs(x - {o}) / {w}, 0.5) - 0.5")
            forms.append(f"ge({o}, {m}) * 0.5 + 0.25")
        return r.choice(forms)

    def tsk_value(self, lo, hi, inputs, outputs_before):
        """A Takagi-Sugeno term: (type, parameters)."""
        r = self.r
        k = r.random()
        if k < 0.45:
            v = self.lattice(lo, hi, r.randint(-1, 9))
            return "Constant", num(v)
        if k < 0.8:
            coeffs = [r.choice([-2, -1, -0.5, 0, 0.25, 0.5, 1, 2, 3]) for _ in inputs]
            coeffs.append(self.lattice(lo, hi, r.randint(0, 8)))
            return "Linear", " ".join(num(v) for v in coeffs)
        names = [n for n, _, _ in inputs]
        a = r.choice(names)
        b = r.choice(names)
        lo_, hi_, mid = lit(lo), lit(hi), lit((lo + hi) / 2)
        forms = [
            f"{a} * 2 + {lo_}",
            f"{a} + {b} / 2",
            f"{a} * {b}",
            f"max({a}, {b})",
            f"min({b}, {a}) + max(x, {a})",
            f"min({a}, {hi_})",
            f"fabs({a} - {b})",
            f"{r.choice(UNARY)}({a}) + {mid}",
            f"{r.choice(BINARY_FN)}({a}, {b})",
            f"{a} ^ 2 - {b}",
            f"{hi_} - {a}",
            f"x * {hi_} + (1 - x) * {lo_}",
            f".-{a} ^ 2 + {hi_}",
            f"~{a} + {hi_}",
            f"{a} % 3 + x",
            f"2 ^ .-1 * {a}",
            f"{a} ** 2 / 4",
        ]
        if self.chance(0.7):
            forms = [f for f in forms if not EXOTIC.search(f)]
        if outputs_before and self.chance(0.2):
            forms.append(f"{r.choice(outputs_before)} + 1")
        return "Function", r.choice(forms)

    # ---- variables -----------------------------------------------------

    def ranges(self):
        r = self.r
        lo = r.choice([-10, -1, 0, 0, 0, 0.5, 2, -100])
        width = r.choice([1, 1, 2, 4, 8, 10, 16, 100, 0.5])
        return float(lo), float(lo + width)

    def term_names(self, k):
        pool = ["A", "B", "C", "D", "E", "F", "G", "H"]
        names = pool[:k]
        if self.chance(0.1):
            names = [n.lower() + "_" + str(i) for i, n in enumerate(names)]
        return names

    def input_var(self, i, var_names):
        name = var_names[i]
        lo, hi = self.ranges()
        k = self.r.randint(1, 5)
        terms = []
        for t in self.term_names(k):
            if self.chance(0.01):
                terms.append((t, "Constant", num(self.r.choice([0, 0.3, 1]))))
                continue
            kind = self.r.choice(SHAPES)
            terms.append((t, kind, self.shape(kind, lo, hi, var_names, name)))
        lines = [f"InputVariable: {name}"]
        if self.chance(0.01):
            lines.append("  enabled: false")
        else:
            lines.append("  enabled: true")
        lines.append(f"  range: {num(lo)} {num(hi)}")
        lines.append(f"  lock-range: {'true' if self.chance(0.25) else 'false'}")
        lines += [f"  term: {t} {kind} {p}" for t, kind, p in terms]
        return (name, lo, hi), terms, lines

    def output_var(self, name, inputs, outputs_before, var_names, style):
        r = self.r
        lo, hi = self.ranges()
        k = r.randint(1, 5)
        terms = []
        if style == "tsk":
            for t in self.term_names(k):
                kind, p = self.tsk_value(lo, hi, inputs, outputs_before)
                terms.append((t, kind, p))
            defuzz = r.choice(["WeightedAverage", "WeightedSum"])
            defuzz += " " + r.choice(["TakagiSugeno", "Automatic", "TakagiSugeno", ""])
            aggregation = r.choice(["none", "none"] + SNORMS)
        elif style == "tsukamoto":
            for t in self.term_names(k):
                kind = r.choice(MONOTONIC)
                terms.append((t, kind, self.shape(kind, lo, hi, [], name)))
            defuzz = r.choice(["WeightedAverage", "WeightedSum"])
            defuzz += " " + r.choice(["Tsukamoto", "Automatic"])
            aggregation = r.choice(["none"] + SNORMS)
        else:
            for t in self.term_names(k):
                if self.chance(0.02):
                    terms.append((t, "Constant", num(r.choice([0.3, 1]))))
                    continue
                kind = r.choice(SHAPES)
                terms.append((t, kind, self.shape(kind, lo, hi, [], name)))
            defuzz = r.choice(INTEGRALS)
            if self.chance(0.85):
                defuzz += " " + str(r.choice([10, 37, 50, 100, 200, 500, 1000]))
            elif self.degenerate and self.chance(0.5):
                defuzz += " " + str(r.choice([1, 2, 3]))
            aggregation = r.choice(SNORMS + ["Maximum", "Maximum"])
        lines = [f"OutputVariable: {name}"]
        lines.append("  enabled: " + ("false" if self.chance(0.01) else "true"))
        lines.append(f"  range: {num(lo)} {num(hi)}")
        lines.append(f"  lock-range: {'true' if self.chance(0.25) else 'false'}")
        lines.append(f"  aggregation: {aggregation}")
        lines.append(f"  defuzzifier: {defuzz.strip()}")
        default = "nan" if self.chance(0.5) else num(self.lattice(lo, hi, r.randint(-2, 10)))
        lines.append(f"  default: {default}")
        lines.append(f"  lock-previous: {'true' if self.chance(0.25) else 'false'}")
        lines += [f"  term: {t} {kind} {p}" for t, kind, p in terms]
        return (name, lo, hi), terms, lines

    # ---- rules ---------------------------------------------------------

    def proposition(self, inputs_terms, concluded):
        r = self.r
        if concluded and self.chance(0.1):
            var, term = r.choice(concluded)
        else:
            var, terms = r.choice(inputs_terms)
            if self.chance(0.05):
                return f"{var} is any"
            term = r.choice(terms)
        hedges = []
        while self.chance(0.3) and len(hedges) < 3:
            hedges.append(r.choice(HEDGES))
        return " ".join([var, "is"] + hedges + [term])

    def antecedent(self, inputs_terms, concluded, depth=0):
        if depth >= 2 or self.chance(0.4 + 0.2 * depth):
            return self.proposition(inputs_terms, concluded)
        parts = [self.antecedent(inputs_terms, concluded, depth + 1) for _ in range(self.r.randint(2, 3))]
        ops = [self.r.choice(["and", "or"]) for _ in parts[1:]]
        text = parts[0]
        for op, p in zip(ops, parts[1:]):
            text += f" {op} {p}"
        return f"({text})" if depth > 0 and self.chance(0.7) else text

    def conclusion(self, outputs_terms):
        r = self.r
        chosen = r.sample(outputs_terms, r.randint(1, len(outputs_terms)))
        parts = []
        for var, terms in chosen:
            hedges = [r.choice(HEDGES)] if self.chance(0.08) else []
            term = r.choice(terms)
            parts.append((var, term, " ".join([var, "is"] + hedges + [term])))
        return parts

    def activation(self):
        r = self.r
        k = r.random()
        if k < 0.55:
            return "General"
        return r.choice(
            [
                "Proportional",
                f"First {r.randint(1, 3)} {r.choice([0, 0.1, 0.25, 0.5])}",
                f"Last {r.randint(1, 3)} {r.choice([0, 0.1, 0.25, 0.5])}",
                f"Highest {r.randint(1, 3)}",
                f"Lowest {r.randint(1, 3)}",
                f"Threshold {r.choice(['<', '<=', '==', '!=', '>=', '>'])} {r.choice([0, 0.25, 0.5, 0.75, 1])}",
            ]
        )

    def rule_blocks(self, inputs_terms, outputs_terms, style, weighted_only):
        r = self.r
        lines = []
        concluded = []
        shared_implication = r.choice(TNORMS)
        for b in range(r.randint(1, 3)):
            lines.append(f"RuleBlock: block{b}")
            lines.append("  enabled: " + ("false" if self.chance(0.05) else "true"))
            lines.append(f"  conjunction: {r.choice(TNORMS)}")
            lines.append(f"  disjunction: {r.choice(SNORMS)}")
            implication = shared_implication if self.chance(0.9) else r.choice(TNORMS)
            if weighted_only and self.chance(0.5):
                implication = "none"
            lines.append(f"  implication: {implication}")
            activation = self.activation()
            lines.append(f"  activation: {activation}")
            # Chained conditions read only terms earlier blocks concluded
            # (under general activation, earlier rules of this block too).
            readable = list(concluded)
            for _ in range(r.randint(1, 7)):
                text = "if " + self.antecedent(inputs_terms, readable if style == "mamdani" else [])
                parts = self.conclusion(outputs_terms)
                text += " then " + " and ".join(p for _, _, p in parts)
                if self.chance(0.25):
                    w = r.choice([0, 0.25, 0.5, 0.75, 1])
                    if self.degenerate and self.chance(0.3):
                        w = r.choice([1.5, -0.5, 2])
                    text += f" with {num(w)}"
                lines.append(f"  rule: {text}")
                done = [(v, p.split()[-1]) for v, _, p in parts]
                concluded += done
                if activation == "General":
                    readable += done
        return lines

    # ---- engine and inputs ----------------------------------------------

    def engine(self, name):
        r = self.r
        style = r.choices(["mamdani", "tsk", "tsukamoto"], weights=[0.55, 0.35, 0.1])[0]
        n_in = r.choice([1, 1, 2, 2, 2, 3])
        n_out = r.choice([1, 1, 2, 3])
        in_names = [f"in{i}" for i in range(n_in)]
        out_names = [f"out{i}" for i in range(n_out)]
        var_names = in_names + out_names
        lines = [f"Engine: {name}"]
        inputs, inputs_terms = [], []
        for i in range(n_in):
            v, terms, ls = self.input_var(i, var_names)
            inputs.append(v)
            inputs_terms.append((v[0], [t for t, _, _ in terms]))
            lines += ls
        outputs_terms = []
        styles = []
        for i, out in enumerate(out_names):
            st = style if self.chance(0.85) else r.choice(["mamdani", "tsk", "tsukamoto"])
            styles.append(st)
            v, terms, ls = self.output_var(out, inputs, out_names[:i], var_names, st)
            outputs_terms.append((out, [t for t, _, _ in terms]))
            lines += ls
        lines += self.rule_blocks(inputs_terms, outputs_terms, style, "mamdani" not in styles)
        return "\n".join(lines) + "\n", inputs

    def rows(self, inputs):
        """Input rows: a lattice grid with range ends, outside points and NaN."""
        r = self.r
        per = {1: 17, 2: 9, 3: 5}[len(inputs)]
        axes = []
        for _, lo, hi in inputs:
            axis = [lo + (hi - lo) * j / (per - 1) for j in range(per)]
            if self.chance(0.7):
                axis.append(lo - (hi - lo) / 4)
            if self.chance(0.7):
                axis.append(hi + (hi - lo) / 4)
            axes.append(axis)
        rows = list(itertools.product(*axes))
        for _ in range(12):
            rows.append(tuple(lo + (hi - lo) * r.random() for _, lo, hi in inputs))
        if self.chance(0.5):
            for _ in range(2):
                row = [lo + (hi - lo) * r.random() for _, lo, hi in inputs]
                row[r.randrange(len(row))] = math.nan
                rows.append(tuple(row))
        return rows


def table(engine, rows):
    names = [v.name for v in engine.input_variables] + [v.name for v in engine.output_variables]
    lines = [" ".join(names)]
    for row in rows:
        for v, x in zip(engine.input_variables, row):
            v.value = x
        engine.process()
        values = list(row) + [float(np.asarray(v.value).reshape(-1)[-1]) for v in engine.output_variables]
        lines.append(" ".join("nan" if math.isnan(x) else repr(float(x)) for x in values))
    return "\n".join(lines) + "\n"


def fld_for(fll_text, rows):
    """The FLD table pyfuzzylite computes for an FLL text on the rows."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        engine = fl.FllImporter().from_string(fll_text)
        return table(engine, rows)


def main(n, seed, out):
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    refused = []
    written = 0
    for k in range(n):
        name = f"e{seed}_{k}"
        g = Gen(random.Random(f"{seed}/{k}"))
        text, inputs = g.engine(name)
        try:
            fld = fld_for(text, g.rows(inputs))
        except Exception as e:  # noqa: BLE001 - any refusal is reported, not fatal
            refused.append(f"{name}: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}")
            (out / f"{name}.pyfl-refused.fll").write_text(text)
            continue
        (out / f"{name}.fll").write_text(text)
        (out / f"{name}.fld").write_text(fld)
        written += 1
    (out / "pyfuzzylite-refused.txt").write_text("\n".join(refused) + ("\n" if refused else ""))
    print(f"{written} engines written to {out}, {len(refused)} refused by pyfuzzylite")


if __name__ == "__main__":
    main(int(sys.argv[1]), int(sys.argv[2]), sys.argv[3])
