#!/usr/bin/python3
"""Checks DIR/report.html against DIR/results.json and the trajectory CSVs:
well-formed HTML (every element closed in order), every section (summary,
drawings, plots, tables), the numbers of the visible summary and of the
embedded data equal to those of results.json, the plots' data equal to the
CSVs' samples. Exit 0 if it holds, 1 with every problem on stderr if not."""
import csv
import html.parser
import io
import json
import math
import pathlib
import sys

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "param",
        "source", "track", "wbr"}


class Page(html.parser.HTMLParser):
    """The page's element tree, as far as the checks need it: ids, classes,
    the text under each id'd element, the scripts' text."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.problems = [], []
        self.by_id, self.text_of, self.attrs_of = {}, {}, {}
        self.scripts = []  # (attrs, text)
        self.classes = {}  # class -> count
        self.rows = {}  # table id -> [[(attrs, text)...]...]
        self.row_attrs = {}  # table id -> [<tr>'s attrs...]
        self._table = None
        self.legs = []  # per leg drawing: {"attrs": <svg>'s attrs, "parts": [(tag, attrs, text)...]}
        self._leg = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.stack.append((tag, a, []))
        for c in a.get("class", "").split():
            self.classes[c] = self.classes.get(c, 0) + 1
        if "id" in a:
            if a["id"] in self.by_id:
                self.problems.append(f"id {a['id']} twice")
            self.by_id[a["id"]] = tag
            self.attrs_of[a["id"]] = a
        if tag == "svg" and "leg" in a.get("class", "").split():
            self._leg = {"attrs": a, "parts": []}
            self.legs.append(self._leg)
        if tag == "table":
            self._table = a.get("id")
            self.rows[self._table] = []
        if tag == "tr" and self._table is not None:
            self.rows[self._table].append([])
            self.row_attrs.setdefault(self._table, []).append(a)
        if tag in VOID:
            self.stack.pop()

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.handle_endtag(tag)

    def handle_endtag(self, tag):
        if tag in VOID:
            return
        if not self.stack or self.stack[-1][0] != tag:
            open_tag = self.stack[-1][0] if self.stack else "nothing"
            self.problems.append(f"</{tag}> closes <{open_tag}> at line {self.getpos()[0]}")
            return
        name, a, text = self.stack.pop()
        joined = "".join(text)
        if "id" in a:
            self.text_of[a["id"]] = joined
        if name == "script":
            self.scripts.append((a, joined))
        if name in ("td", "th") and self._table is not None and self.rows[self._table]:
            self.rows[self._table][-1].append((a, joined))
        if name == "table":
            self._table = None
        if self._leg is not None:
            if name == "svg":
                self._leg = None
            elif name in ("line", "rect", "polygon", "circle"):
                self._leg["parts"].append((name, a, joined))
        if self.stack:  # an element's text is its parent's too
            self.stack[-1][2].append(joined)

    def handle_data(self, data):
        if self.stack:
            self.stack[-1][2].append(data)


def g4(x):
    return "%.4g" % x


def plotted(x):
    return float("%.6g" % x)


# report.hpp's limits.
MAX_CURVE_POINTS, MAX_SOLUTIONS, MAX_SVG_POINTS, PAGE_ROWS = 200, 4000, 1000, 25


def curve_points(n):
    """The samples a curve plots (report.cpp's curve_points): every k-th, the last kept."""
    step = 1 if n <= MAX_CURVE_POINTS - 1 else math.ceil(n / (MAX_CURVE_POINTS - 1))
    out = list(range(0, n, step))
    if out and out[-1] != n - 1:
        out.append(n - 1)
    return out


def near(a, b):
    return abs(a - b) <= 1e-9 * max(1.0, abs(a), abs(b))


def cone_segment(cone):
    """Mass and centre of mass [m from the link's joint] of a uniform
    truncated cone, from its shape: the integrals of pi r(s)^2 and s pi r(s)^2
    over its length (r linear in s), independently of limbmatch's code."""
    length, a, b, rho = cone["length"], cone["radius_proximal"], cone["radius_distal"], cone["density"]
    k = a * a + a * b + b * b
    mass = rho * math.pi * length * k / 3
    com = cone.get("start", 0.0) + length * (a * a + 2 * a * b + 3 * b * b) / (4 * k)
    return mass, com


def job_cones(job_file):
    """The cones a job file gives, per limb ("reference", "fixed thigh", ...)
    and link: the input that results.json's "cone" entries must carry."""
    # As the run was given it: from where it ran, else from the source tree.
    for path in (pathlib.Path(job_file), pathlib.Path(__file__).resolve().parents[1] / job_file):
        try:
            job = json.load(open(path))
            break
        except (OSError, ValueError):
            continue
    else:
        return None
    out = {}
    for link in ("thigh", "shank"):
        out[("reference", link)] = job.get("reference", {}).get(link, {}).get("cones", [])
        out[("design", link)] = job.get("design", {}).get(link, {}).get("fixed", {}).get("cones", [])
    return out


def check_drawings(page, results, limbs, d, problems):
    """Every segment that came from a cone is drawn as a trapezoid to scale:
    its ends where the cone starts and ends on its link, its half-widths the
    radii, its title its mass and radii; every other segment as a bar. The
    cone's shape in results.json gives the segment's mass and centre of mass,
    and the job's cones are all there."""
    def expect(ok, what):
        if not ok:
            problems.append(what)
    limbs = [results["reference_limb"]] + limbs
    expect(len(page.legs) == len(limbs), f"{len(page.legs)} leg drawings, {len(limbs)} limbs")
    for n, (leg, limb) in enumerate(zip(page.legs, limbs)):
        scale = float(leg["attrs"].get("data-px-per-m", "nan"))
        links = [a for tag, a, _ in leg["parts"] if tag == "line" and a.get("class") == "link"]
        cones = [(a, t) for tag, a, t in leg["parts"] if tag == "polygon" and a.get("class") == "cone"]
        bars = [a for tag, a, _ in leg["parts"] if tag == "rect" and a.get("class") == "segment"]
        want = [(k, s) for k in ("thigh", "shank") for s in limb[k].get("segments", [])]
        expect(len(cones) == sum(1 for _, s in want if "cone" in s), f"drawing {n}: {len(cones)} cones drawn")
        expect(len(bars) == sum(1 for _, s in want if "cone" not in s), f"drawing {n}: {len(bars)} bars drawn")
        expect(len(links) == 2, f"drawing {n}: {len(links)} links")
        drawn = iter(cones)
        for k, s in want:
            if "cone" not in s:
                continue
            c = s["cone"]
            mass, com = cone_segment(c)
            expect(near(mass, s["mass"]) and near(com, s["com"]),
                   f"drawing {n} {k}: the cone {c} has mass {mass} at {com}, its segment {s['mass']} at {s['com']}")
            a, title = next(drawn, ({}, ""))
            if len(links) != 2 or not a:
                continue
            top = float(links[0 if k == "thigh" else 1]["y1"])
            pts = [tuple(map(float, p.split(","))) for p in a.get("points", "").split()]
            if len(pts) != 4:
                problems.append(f"drawing {n} {k}: cone with points {a.get('points')}")
                continue
            ends = (top + c.get("start", 0.0) * scale, top + (c.get("start", 0.0) + c["length"]) * scale)
            half = (c["radius_proximal"] * scale, c["radius_distal"] * scale)
            centre = (pts[0][0] + pts[1][0]) / 2
            got_ends = (pts[0][1], pts[1][1], pts[2][1], pts[3][1])
            got_half = ((pts[1][0] - pts[0][0]) / 2, (pts[2][0] - pts[3][0]) / 2)
            close = lambda x, y: abs(x - y) <= 1e-3 * max(1.0, abs(y))  # noqa: E731 - the SVG's 6 digits
            expect(all(close(g, w) for g, w in zip(got_ends, (ends[0], ends[0], ends[1], ends[1]))) and
                   all(close(g, w) for g, w in zip(got_half, half)) and
                   close((pts[2][0] + pts[3][0]) / 2, centre),
                   f"drawing {n} {k}: cone drawn at {pts}, results.json's {c} gives ends {ends}, half-widths {half}")
            for figure in (g4(s["mass"]) + " kg", g4(c["radius_proximal"]) + " m", g4(c["radius_distal"]) + " m"):
                expect(figure in title, f"drawing {n} {k}: cone title {title!r} lacks {figure!r}")
    # The job's cones, each in results.json with its shape: the reference's
    # in reference_limb, the fixed parts' in every design's limb.
    given = job_cones(results.get("source", "")) if results.get("source") else None
    if given is None:
        return
    shape = lambda c: tuple(c.get(key, 0.0) for key in ("start", "length", "radius_proximal", "radius_distal", "density"))  # noqa: E731
    for (where, k), cones in given.items():
        if not cones or (where == "reference" and "anthropometry" in results["job"]["reference"]):
            continue
        for limb in ([results["reference_limb"]] if where == "reference" else [x["limb"] for x in results["designs"]]):
            carried = [shape(s["cone"]) for s in limb[k].get("segments", []) if "cone" in s]
            expect(carried == [shape(c) for c in cones], f"{where} {k}: cones {carried} in results.json, "
                                                         f"{[shape(c) for c in cones]} in the job")


def main(directory):
    d = pathlib.Path(directory)
    problems = []
    expect = lambda ok, what: ok or problems.append(what)  # noqa: E731
    results = json.load(open(d / "results.json"))
    text = open(d / "report.html", encoding="utf-8").read()
    page = Page()
    page.feed(text)
    page.close()
    problems += page.problems
    expect(not page.stack, f"unclosed elements: {[t for t, _, _ in page.stack]}")
    expect(text.startswith("<!DOCTYPE html>"), "no doctype")
    for section in ("summary", "drawings", "plots", "tables"):
        expect(page.by_id.get(section) == "section", f"no section {section}")
    # Self-contained: nothing is fetched.
    for needle in ("src=\"http", "href=\"http", "<link ", "src=\"//"):
        expect(needle not in text, f"the page loads something: {needle}")

    data = json.loads(next(t for a, t in page.scripts if a.get("id") == "limbmatch-data"))
    s, search = data["summary"], results["search"]
    for key in ("points", "solutions", "pareto_count", "degenerate"):
        expect(s[key] == search[key], f"summary {key}: {s[key]} != {search[key]}")
    expect(s["run_id"] == results["run_id"], "run id")
    expect(page.text_of["summary-points"].startswith(str(search["points"]) + " "), "visible points")
    expect(page.text_of["summary-solutions"].startswith(str(search["solutions"]) + " "), "visible solutions")

    found = [b for b in results["best"] if b["found"]]
    expect(len(s["best"]) == len(found), "best count")
    designs = {x["label"]: x for x in results["designs"]}
    for b, shown in zip(found, s["best"]):
        for key in ("objective", "label", "origin", "total_mass", "prosthesis_mass", "saving", "verified"):
            expect(shown.get(key) == b.get(key), f"best {b['objective']} {key}: {shown.get(key)} != {b.get(key)}")
        li = page.text_of["summary-best"]
        phrase = f"{g4(b['total_mass'])} kg"
        if "saving" in b:
            change = -b["saving"]["percent"]
            phrase += ", %s %% total mass" % ("+0" if abs(change) < 1e-9 else "%+.4g" % change)
        design = designs[b["label"]]
        if "verification" in design:
            n = len(design["verification"]["scenarios"])
            if design["verification"]["verified"]:
                phrase += f", verified on {n} scenario" + ("" if n == 1 else "s")
            else:
                phrase += ", not verified"
        expect(phrase in li, f"visible answer for {b['objective']}: {phrase!r} not in {li!r}")
        expect(f"prosthesis {g4(b['prosthesis_mass'])} kg" in li, f"prosthesis mass of {b['objective']}")

    # Drawings: the reference and each found objective's answer.
    expect(page.classes.get("leg", 0) == 1 + len(found), f"{page.classes.get('leg', 0)} leg drawings")
    masses = sum(len(designs[b["label"]]["limb"][k].get("masses", [])) for b in found for k in ("thigh", "shank"))
    masses += sum(len(results["reference_limb"][k].get("masses", [])) for k in ("thigh", "shank"))
    expect(page.classes.get("mass", 0) == masses, f"{page.classes.get('mass', 0)} point masses drawn, {masses} in all")

    check_drawings(page, results, [designs[b["label"]]["limb"] for b in found], d, problems)

    # Plots: a div per figure, the figures the run calls for.
    names = [f["name"] for f in data["figures"]]
    scenarios = len(results["job"]["verify"]["scenarios"]) if results["job"]["verify"]["enabled"] else 0
    has_csv = (d / "trajectory_reference_scenario0.csv").exists()
    wanted = ([f"trajectories_scenario{k}" for k in range(scenarios)] + ["swing"] if has_csv else [])
    wanted.append("design_space")
    if isinstance(results["job"]["match"], dict) and results["job"]["match"].get("level") == "similar":
        wanted.append("lambda")
    if "nearest" in results:
        wanted.append("nearest")
    expect(names == wanted, f"figures {names}, wanted {wanted}")
    for n in names:
        expect(page.by_id.get("fig-" + n) == "div", f"no div for figure {n}")
    for f in data["figures"]:
        spec = json.dumps(f["spec"], ensure_ascii=False)
        if f["name"].startswith("trajectories_scenario"):
            k = int(f["name"][len("trajectories_scenario"):])
            rows = f["spec"]["datasets"]["swing"]
            ref = [r for r in rows if r["design"] == "reference"]
            with open(d / f"trajectory_reference_scenario{k}.csv") as fh:
                samples = list(csv.DictReader(fh))
            expect(len(ref) > 0, f"scenario {k}: no reference rows")
            shown = curve_points(len(samples))
            expect(len(ref) == len(shown), f"scenario {k}: {len(ref)} reference rows, {len(shown)} samples to plot")
            for r, row in zip(ref, [samples[i] for i in shown]):
                want = (plotted(float(row["t"])), plotted(float(row["hip"]) * 180 / math.pi),
                        plotted(math.hypot(float(row["hip_force_x"]), float(row["hip_force_y"]))))
                got = (r["t"], r["hip"], r["hip_force"])
                if not all(near(a, b) for a, b in zip(got, want)):
                    problems.append(f"scenario {k}: plotted {got} != samples {want}")
                    break
            events = [e["t"] for e in f["spec"]["datasets"]["events"]]
            expect(events == [e["t"] for e in results["reference_swings"][k]["events"]], f"scenario {k} events")
            for title in ("time t [s]", "hip angle θ1 [deg]", "knee flexion κ [deg]", "[N]"):
                expect(title in spec, f"{f['name']}: no axis {title}")
        if f["name"] in ("design_space", "lambda"):
            if f["name"] == "design_space":
                expect("total mass [kg]" in spec and "M1/M2 [-]" in spec, "design space axes")
            else:
                expect("total mass [kg]" in spec and "lambda [-]" in spec, "lambda axes")
            solutions, marked = f["spec"]["layer"]
            pts = marked["data"]["values"]
            expect(sum(1 for p in pts if p["set"] == "Pareto set") == len(search["pareto"]), "Pareto points")
            # The solutions (inline CSV): every k-th of the sample, as results.json has them.
            sample = search["sample"]
            step = 1 if len(sample) <= MAX_SOLUTIONS else math.ceil(len(sample) / MAX_SOLUTIONS)
            rows = list(csv.DictReader(io.StringIO(solutions["data"]["values"])))
            expect(len(rows) == len(range(0, len(sample), step)), f"{len(rows)} solution points")
            for row, want in zip(rows, sample[::step]):
                got = tuple(float(row[k]) for k in ("total_mass", "mass_ratio", "lambda"))
                if got != tuple(plotted(want[k]) for k in ("total_mass", "mass_ratio", "lambda")):
                    problems.append(f"{f['name']}: solution {got} != results.json's {want.get('index', want)}")
                    break
            legend = f"solutions ({len(rows)} of {search['solutions']})"
            expect(legend in spec, f"{f['name']}: no legend entry {legend!r}")
            if len(rows) < search["solutions"]:
                expect(f"{len(rows)} of the {search['solutions']} solutions" in f["title"], f"{f['name']}: count")
            expect(f["renderer"] == ("canvas" if len(rows) > MAX_SVG_POINTS else "svg"), f"{f['name']} renderer")

    # Tables: the page's data holds every row's cells (HTML), the page's
    # HTML the first page of them.
    table_rows = {}
    for table in ("designs-table", "pareto-table") + (("nearest-table",) if "nearest" in results else ()):
        cells = data["tables"][table]
        part = Page()
        part.feed(f'<table id="{table}"><tbody>' + "".join(f"<tr>{r}</tr>" for r in cells) + "</tbody></table>")
        part.close()
        problems.extend(f"{table} rows: {p}" for p in part.problems)
        table_rows[table] = [page.rows[table][0]] + part.rows[table]
        expect(page.rows[table][1:] == part.rows[table][:PAGE_ROWS], f"{table}: the HTML's rows are not the first page")
    # Every design (the first 500), its figures as in results.json: the
    # variables, coefficients and every matched coefficient's residual.
    page.rows = table_rows
    rows = page.rows["designs-table"][1:]
    expect(len(rows) == min(500, len(results["designs"])), f"{len(rows)} design rows")
    header = [t for _, t in page.rows["designs-table"][0]]
    level = search["level"]
    matched = {"kinematic": "abdefh", "similar": "abdefh", "full": "abdefhks"}.get(level, "abdefhks")
    expect([h for h in header if h.startswith("residual ")] == [f"residual {c}" for c in matched],
           f"residual columns {header}")
    for row, design in zip(rows, results["designs"]):
        expect(row[0][1] == design["label"], f"row {row[0][1]} != {design['label']}")
        shown = {h: a.get("data-v") for h, (a, _) in zip(header, row)}
        want = {"total mass [kg]": design["total_mass"], "max residual": design["max_residual"]}
        want.update({k: v for k, v in design["variables"].items()})
        want.update({c: design["coefficients"][c] for c in "abdefhks"})
        want.update({f"residual {c}": design["residuals"][c] for c in matched})
        for h, v in want.items():
            if shown.get(h) is None or float(shown[h]) != v:
                problems.append(f"{design['label']} {h}: shown {shown.get(h)}, results.json {v}")

    # The Pareto table shows designs equal to 1e-9 once.
    distinct = []
    for p in search["pareto"]:
        if not any(near(q["total_mass"], p["total_mass"]) and
                   all(near(q["variables"][k], p["variables"][k]) for k in p["variables"]) for q in distinct):
            distinct.append(p)
    expect(len(page.rows["pareto-table"]) - 1 == min(500, len(distinct)),
           f"{len(page.rows['pareto-table']) - 1} Pareto rows, {len(distinct)} distinct designs")
    header = [t for _, t in page.rows["pareto-table"][0]]
    for row, want in zip(page.rows["pareto-table"][1:], distinct):
        shown = {h: a.get("data-v") for h, (a, _) in zip(header, row)}
        for h, v in [("total mass [kg]", want["total_mass"]), ("max residual", want["max_residual"])] + \
                list(want["variables"].items()):
            if shown.get(h) is None or float(shown[h]) != v:
                problems.append(f"Pareto row {shown.get('#')} {h}: shown {shown.get(h)}, results.json {v}")

    # The nearest front: a row per budget, its figures as in results.json.
    if "nearest" in results:
        front = results["nearest"]["front"]
        rows = page.rows.get("nearest-table", [])[1:]
        expect(len(rows) == len(front), f"{len(rows)} nearest rows, {len(front)} budgets")
        value = lambda cell: None if cell[0].get("data-v") is None else float(cell[0]["data-v"])  # noqa: E731
        for row, f in zip(rows, front):
            expect(value(row[0]) == f["budget"], f"nearest row budget {row[0]}")
            if f["found"]:
                dev = f["deviation_bodies"]
                expect(row[1][1] == f["label"], f"nearest row {row[1][1]} != {f['label']}")
                for column, want in ((2, f["total_mass"]), (5, dev["max_hip_angle_deg"]),
                                     (6, dev["max_knee_angle_deg"]), (9, dev["max_event_time_ms"]),
                                     (11, dev["value"])):
                    expect(value(row[column]) == want, f"{f['label']} column {column}: {row[column]} != {want}")

    for p in problems:
        print(f"{d}/report.html: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(max(main(a) for a in sys.argv[1:]))
