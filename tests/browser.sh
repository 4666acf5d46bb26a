#!/bin/sh
# The batch's report page in a real browser (headless Chromium): it
# renders, nothing overflows the page's width (a long fit report wraps, a
# figure scales), and every figure has its elements (a title, axes' text,
# drawn data, a legend).  The checks run in the page (a script added to a
# copy of it) and are read back from the DOM Chromium dumps.
# Usage: tests/browser.sh MATFIT; prints "browser: N passed, N failed".
M=${1:-build/matfit}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
if ! command -v chromium >/dev/null 2>&1; then
    echo "FAIL: chromium is not installed; make deps installs it" >&2
    echo "browser: 0 passed, 1 failed"; exit 1
fi
"$M" batch datasets/cpla-ref -o "$T/out" > /dev/null 2>&1 || {
    echo "FAIL: the reference batch failed" >&2; echo "browser: 0 passed, 1 failed"; exit 1; }
# the checks, appended to a copy of the page (the page itself has no script)
sed 's|</body></html>||' "$T/out/report.html" > "$T/out/check.html"
cat >> "$T/out/check.html" <<'JS'
<script>
(function () {
  var r = {width: window.innerWidth, page: document.documentElement.scrollWidth,
           figures: [], pres: 0, wide_pres: 0, title: document.title};
  document.querySelectorAll('figure').forEach(function (f, i) {
    var s = f.querySelector('svg'), b = s ? s.getBoundingClientRect() : null;
    var drawn = s ? s.querySelectorAll('path, polyline, polygon, circle, line').length : 0;
    var texts = s ? Array.prototype.map.call(s.querySelectorAll('text'),
                      function (t) { return t.textContent.trim(); })
                      .filter(function (t) { return t.length; }) : [];
    r.figures.push({id: f.previousElementSibling ? f.previousElementSibling.id : '',
                    svg: !!s, right: b ? b.right : 0, height: b ? b.height : 0,
                    drawn: drawn, texts: texts.length, sample: texts.slice(0, 3)});
  });
  document.querySelectorAll('pre').forEach(function (p) {
    r.pres++; if (p.scrollWidth > p.clientWidth + 1) r.wide_pres++;
  });
  var o = document.createElement('pre'); o.id = 'mf-check';
  o.textContent = JSON.stringify(r); document.body.appendChild(o);
})();
</script></body></html>
JS
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$T/profile" --window-size=1100,3000 --virtual-time-budget=5000 \
    --dump-dom "file://$T/out/check.html" > "$T/dom.html" 2> "$T/chromium.err"
python3 - "$T/dom.html" <<'PY'
import html, json, re, sys
dom = open(sys.argv[1], encoding="utf-8", errors="replace").read()
m = re.search(r'<pre id="mf-check">(.*?)</pre>', dom, re.S)
passed = failed = 0
def check(ok, what):
    global passed, failed
    if ok: passed += 1
    else:
        failed += 1; print("FAIL: " + what, file=sys.stderr)
check(m is not None, "the page did not render (no result from its script)")
if m:
    r = json.loads(html.unescape(m.group(1)))
    check(r["title"] == "matfit batch report", "the page's title: %r" % r["title"])
    check(r["page"] <= r["width"], "the page overflows: %d px wide in a %d px window"
          % (r["page"], r["width"]))
    check(r["pres"] >= 5 and r["wide_pres"] == 0,
          "%d of %d fit reports overflow their box" % (r["wide_pres"], r["pres"]))
    check(len(r["figures"]) >= 10, "%d figures on the page" % len(r["figures"]))
    for f in r["figures"]:
        name = f["id"] or "a figure"
        check(f["svg"], name + ": no SVG")
        check(f["right"] <= r["width"], "%s: %d px past the window's right edge"
              % (name, f["right"] - r["width"]))
        check(f["height"] > 100, "%s: drawn %d px high" % (name, f["height"]))
        check(f["drawn"] >= 5, "%s: %d drawn elements" % (name, f["drawn"]))
        check(f["texts"] >= 6, "%s: %d texts (title, ticks, labels, legend)"
              % (name, f["texts"]))
print("browser: %d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
PY
