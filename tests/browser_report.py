#!/usr/bin/python3
"""Loads DIR/report.html in headless Chromium from disk, the network cut off
(tests/chromium_pipe.py), waits until the page says every plot has drawn
(data-rendered on <html>, set when every plot's Vega View has run) and
checks what a reader would see: every plot drew marks (items of its Vega
scene graph, and SVG paths or inked canvas pixels in its div), every cone
of the drawings laid out with the size of its trapezoid, no script
error (the page's own record and Chromium's console and exceptions), the
tables page and sort, a screenshot that is not one colour (taken before
the tables are touched). One browser serves every DIR given.
Exit 0 if so, 1 with the problems on stderr, 77 if there is no chromium.
`--time` prints the milliseconds from navigation to the plots in view and
to every plot drawn, as the page measured them (performance.now()), and the
page's own split."""
import io
import json
import os
import sys

import matplotlib.image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chromium_pipe  # noqa: E402

# Per figure: its Vega scene graph's mark items (axes, legends and titles
# left out), the SVG paths in its div and, for a canvas, the pixels drawn.
FIGURE_STATE = r"""
(function () {
  function items(mark) {
    if (!mark || !mark.items) return 0;
    if (mark.marktype === 'group')
      return mark.items.reduce(function (n, g) {
        return n + (g.items || []).reduce(function (m, child) { return m + items(child); }, 0);
      }, 0);
    return mark.role === 'mark' ? mark.items.length : 0;
  }
  return (window.limbmatchViews || []).map(function (v) {
    var div = document.getElementById('fig-' + v.name), canvas = div.querySelector('canvas'), ink = 0;
    if (canvas) {
      var c = canvas.getContext('2d'), px = c.getImageData(0, 0, canvas.width, canvas.height).data;
      for (var i = 0; i < px.length; i += 4) if (px[i + 3] > 0 && (px[i] < 250 || px[i + 1] < 250 || px[i + 2] < 250)) ++ink;
    }
    return {name: v.name, marks: items(v.view.scenegraph().root), paths: div.querySelectorAll('svg path').length,
            canvas: !!canvas, ink: ink};
  });
})()
"""

# Per table: the rows shown, and what paging and sorting do: the second
# page shows the data's rows 26-50, a click on "total mass [kg]" sorts the
# rows by it (ascending; the whole table, from its first page).
TABLE_STATE = r"""
(function () {
  var data = JSON.parse(document.getElementById('limbmatch-data').textContent);
  return Array.prototype.map.call(document.querySelectorAll('table.sortable'), function (table) {
    var all = data.tables[table.id], body = table.tBodies[0], out = {id: table.id, rows: all.length,
        shown: body.rows.length, page_rows: data.page_rows};
    var next = Array.prototype.find.call(table.parentNode.nextSibling.querySelectorAll('button'),
                                         function (b) { return b.textContent === 'next'; });
    if (next) {
      next.click();
      out.second_page = body.rows.length > 0 && body.rows[0].innerHTML === all[data.page_rows];
    }
    var col = Array.prototype.findIndex.call(table.tHead.rows[0].cells, function (c) { return c.textContent === 'total mass [kg]'; });
    table.tHead.rows[0].cells[col].click();
    var masses = Array.prototype.map.call(body.rows, function (r) { return parseFloat(r.cells[col].getAttribute('data-v')); });
    out.sorted = masses.every(function (m, i) { return i === 0 || masses[i - 1] <= m; });
    var least = Math.min.apply(null, all.map(function (r) { return parseFloat(/data-v="([^"]*)"/.exec(r.split('</td>')[col])[1]); }));
    out.first_is_least = masses.length === 0 || masses[0] === least;
    return out;
  });
})()
"""

# Per leg drawing, each cone's drawn box (px) against the widths its
# trapezoid's points give: the browser lays the cone out where the HTML says.
DRAWING_STATE = r"""
(function () {
  return Array.prototype.map.call(document.querySelectorAll('svg.leg polygon.cone'), function (p) {
    var box = p.getBBox(), xs = Array.prototype.map.call(p.points, function (q) { return q.x; }),
        ys = Array.prototype.map.call(p.points, function (q) { return q.y; });
    return {width: box.width, height: box.height, points_width: Math.max.apply(null, xs) - Math.min.apply(null, xs),
            points_height: Math.max.apply(null, ys) - Math.min.apply(null, ys),
            shown: p.getBoundingClientRect().width > 0};
  });
})()
"""

RENDERED = ("(function () { var h = document.documentElement;"
            " return h.getAttribute('data-rendered') || (h.getAttribute('data-errors') !== '0' && 'errors'); })()")


def figures_of(page):
    text = open(page, encoding="utf-8").read()
    start = text.index('<script type="application/json" id="limbmatch-data">')
    start = text.index(">", start) + 1
    return json.loads(text[start:text.index("</script>", start)])["figures"]


def check(browser, directory, show_time):
    page = os.path.abspath(os.path.join(directory, "report.html"))
    problems = []
    figures = figures_of(page)
    session = browser.open("file://" + page)
    rendered = browser.wait_for(session, RENDERED, timeout=120)
    attr = lambda name: browser.evaluate(session, f"document.documentElement.getAttribute('{name}')")  # noqa: E731
    if show_time:
        timing = json.loads(attr("data-timing") or "{}")
        print(f"{page}: the plots in view drawn in {attr('data-render-ms')} ms, every plot in "
              f"{attr('data-all-ms')} ms " + json.dumps(timing))
    if rendered != str(len(figures)):
        problems.append(f"data-rendered={rendered}, {len(figures)} figures")
    seen, every = attr("data-render-ms"), attr("data-all-ms")
    if seen is None or every is None or float(seen) > float(every):
        problems.append(f"the plots in view drawn at {seen} ms, every plot at {every} ms")
    if attr("data-errors") != "0":
        problems.append(f"script errors: {attr('data-error-text')}")
    problems += [f"chromium: {e}" for e in browser.errors()]
    state = {s["name"]: s for s in browser.evaluate(session, FIGURE_STATE) or []}
    for f in figures:
        s = state.get(f["name"])
        if s is None:
            problems.append(f"figure {f['name']}: no view")
        elif s["marks"] == 0 or (s["paths"] == 0 and s["ink"] == 0):
            problems.append(f"figure {f['name']}: {s['marks']} marks, {s['paths']} SVG paths, "
                            f"{s['ink']} canvas pixels drawn")
    for i, c in enumerate(browser.evaluate(session, DRAWING_STATE) or []):
        if not (c["shown"] and c["width"] > 0 and c["height"] > 0 and abs(c["width"] - c["points_width"]) < 0.5
                and abs(c["height"] - c["points_height"]) < 0.5):
            problems.append(f"cone {i} drawn as {c}")
    img = matplotlib.image.imread(io.BytesIO(browser.screenshot(session)), format="png")
    colours = {tuple(p) for p in img[::7, ::7].reshape(-1, img.shape[-1])[:, :3].tolist()}
    if len(colours) < 16:
        problems.append(f"screenshot has {len(colours)} colours")
    for t in browser.evaluate(session, TABLE_STATE) or []:
        if t["shown"] != min(t["rows"], t["page_rows"]):
            problems.append(f"table {t['id']}: {t['shown']} rows shown of {t['rows']}")
        if t["rows"] > t["page_rows"] and not t.get("second_page"):
            problems.append(f"table {t['id']}: the second page is not the data's rows {t['page_rows'] + 1}-")
        if not (t["sorted"] and t["first_is_least"]):
            problems.append(f"table {t['id']}: a click on total mass does not sort by it")
    browser.send("Target.closeTarget", {"targetId": browser.send("Target.getTargetInfo", session=session)
                                        ["targetInfo"]["targetId"]})
    browser.events.clear()
    return problems


def main(args):
    show_time = "--time" in args
    dirs = [a for a in args if a != "--time"]
    binary = chromium_pipe.find_chromium()
    if binary is None:
        print("no chromium", file=sys.stderr)
        return 77
    failed = False
    with chromium_pipe.Chromium(binary) as browser:
        for d in dirs:
            for p in check(browser, d, show_time):
                print(f"{d}/report.html: {p}", file=sys.stderr)
                failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
