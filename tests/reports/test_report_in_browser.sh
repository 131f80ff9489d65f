#!/usr/bin/env bash
# The smoke report in a real browser (Debian's chromium, headless, offline): every image
# decodes (naturalWidth > 0), the summary grid has a cell for every verdict of
# verdicts.json, every in-page link has its target and every file link its file, and the
# page stays under 10 MB. A checker script is appended to a copy of the page, runs on
# load and writes its findings into the DOM, which chromium dumps. Flags for a root CI
# container: no sandbox, no GPU, no /dev/shm (often 64 MB there).
# Usage: test_report_in_browser.sh SPA_VALIDATE
set -euo pipefail
cli=$1
command -v chromium >/dev/null || { echo "FAIL: chromium is missing: run scripts/install-deps.sh" >&2; exit 1; }
tmp=$(mktemp -d /tmp/spa_browser_test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

OMP_NUM_THREADS=1 "$cli" all --preset smoke --out "$tmp/smoke" >"$tmp/all.log" 2>&1 || fail "all --preset smoke: $(tail -5 "$tmp/all.log")"
report=$tmp/smoke/report
size=$(stat -c %s "$report/index.html")
[ "$size" -lt 10000000 ] || fail "the page is $size bytes, over 10 MB"

sed 's|</body>|<script>\
window.addEventListener("load", () => {\
  const bad = [];\
  for (const img of document.images) if (!img.complete \|\| img.naturalWidth === 0) bad.push("image:" + img.alt);\
  for (const a of document.querySelectorAll("a[href^=\\"#\\"]"))\
    if (!document.getElementById(decodeURIComponent(a.getAttribute("href").slice(1)))) bad.push("anchor:" + a.getAttribute("href"));\
  const out = document.createElement("pre");\
  out.id = "browser-check";\
  out.textContent = "CHECK images=" + document.images.length + " cells=" +\
    document.querySelectorAll("#grid td[id^=\\"cell-\\"]").length + " bad=" + bad.join(",") + " END";\
  document.body.appendChild(out);\
});\
</script></body>|' "$report/index.html" >"$report/check.html"
grep -q 'id = "browser-check"' "$report/check.html" || fail "the checker was not added to the page"

chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --user-data-dir="$tmp/profile" --virtual-time-budget=20000 \
  --dump-dom "file://$report/check.html" >"$tmp/dom.html" 2>"$tmp/chromium.log" ||
  fail "chromium: $(tail -5 "$tmp/chromium.log")"
line=$(grep -o 'CHECK images=[0-9]* cells=[0-9]* bad=.* END' "$tmp/dom.html") || fail "the checker did not run: $(tail -5 "$tmp/chromium.log")"
echo "$line"
images=$(sed 's/.*images=\([0-9]*\).*/\1/' <<<"$line")
cells=$(sed 's/.*cells=\([0-9]*\).*/\1/' <<<"$line")
bad=$(sed 's/.*bad=\(.*\) END/\1/' <<<"$line")
verdicts=$(grep -c '"status": "' "$report/verdicts.json")
[ "$images" -gt 0 ] || fail "no images on the page"
[ -z "$bad" ] || fail "broken on the page: $bad"
[ "$cells" -eq "$verdicts" ] || fail "$cells cells in the summary grid, $verdicts verdicts in verdicts.json"
# File links (the SVGs): each names a file next to the page.
for href in $(grep -o 'href="[^"#][^"]*"' "$report/index.html" | sed 's/^href="//; s/"$//'); do
  [ -f "$report/$href" ] || fail "link to a missing file: $href"
done
echo "PASS: $images images decode, $cells verdict cells, every link has its target, page $size bytes"
