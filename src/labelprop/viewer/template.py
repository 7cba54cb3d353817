"""The review page's HTML, style and script (one file: it must open from disk with no server).

The page reads its frames from the JSON in <script id="data">. URL hash: #frame=N opens frame N;
#selftest moves the slider once the first frame is drawn and records in <body data-selftest>
whether the frame and the canvas changed (tests drive headless Chromium with it)."""

# The page is written out verbatim, so its long HTML and script lines stay whole (the noqa at the end).
PAGE = r"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<style>
body{font:14px system-ui,sans-serif;margin:0;background:#1e1f22;color:#e8e8e8}
header{padding:8px 14px;background:#2b2d31;display:flex;gap:18px;align-items:baseline;flex-wrap:wrap}
header h1{font-size:16px;margin:0}
main{display:flex;gap:14px;padding:12px;flex-wrap:wrap}
#view{max-width:100%;image-rendering:pixelated;border:1px solid #444;background:#000}
#stage{flex:1 1 640px;min-width:320px}
#stage canvas#view{width:100%;max-height:72vh;object-fit:contain}
aside{flex:0 0 220px}
.row{display:flex;gap:10px;align-items:center;margin:6px 0;flex-wrap:wrap}
#slider{flex:1}
#timeline{width:100%;height:34px;display:block;cursor:pointer;background:#111}
button{background:#3a3d44;color:#eee;border:1px solid #555;padding:4px 10px;border-radius:4px;cursor:pointer}
button.on{background:#5865f2}
.legend div{display:flex;align-items:center;gap:6px;margin:2px 0}
.legend span.sw{width:14px;height:14px;border:1px solid #000;display:inline-block}
small,.muted{color:#9aa}
#scale{height:12px;border:1px solid #555;background:linear-gradient(to right,__SCALE__)}
.ticks{display:flex;justify-content:space-between;font-size:12px}
kbd{background:#333;border:1px solid #555;border-radius:3px;padding:0 4px;font-size:12px}
</style></head>
<body data-frame="">
<header><h1>__TITLE__</h1><span id="frame-id">frame</span><span id="frame-info" class="muted"></span></header>
<main>
<section id="stage">
 <canvas id="view"></canvas>
 <div class="row"><button id="play" title="space">&#9654; play</button>
  <input id="slider" type="range" min="0" value="0" aria-label="frame">
  <span id="counter" class="muted"></span></div>
 <canvas id="timeline" height="34" title="keyframes (white ticks) and per-frame accuracy where ground truth exists"></canvas>
 <div class="row">
  <span>overlay</span>
  <button data-mode="labels" title="l">labels</button><button data-mode="confidence" title="c">confidence</button>
  __TRUTH_BUTTON__<button data-mode="unsure" title="u">low confidence</button>
  <button data-mode="none" title="o">none</button></div>
 <div class="row"><label>opacity <input id="opacity" type="range" min="0" max="100" value="60"></label>
  <label>low-confidence threshold <input id="threshold" type="range" min="0" max="100" value="50"> <span id="threshold-value"></span></label>
  <label>speed <select id="fps"><option>5</option><option selected>10</option><option>30</option></select> fps</label></div>
 <p><small>Keys: <kbd>&larr;</kbd>/<kbd>&rarr;</kbd> frame (with <kbd>shift</kbd>: 10), <kbd>space</kbd> play,
  <kbd>j</kbd>/<kbd>k</kbd> previous/next keyframe, <kbd>l</kbd> labels, <kbd>c</kbd> confidence, <kbd>g</kbd> ground truth,
  <kbd>u</kbd> low confidence, <kbd>o</kbd> no overlay, <kbd>[</kbd>/<kbd>]</kbd> opacity, <kbd>Home</kbd>/<kbd>End</kbd>.</small></p>
</section>
<aside><h3>Classes</h3><div class="legend" id="legend"></div>
<h3>Confidence</h3><div id="scale" title="confidence colour scale"></div>
<div class="ticks muted"><span>0 %</span><span>50 %</span><span>100 %</span></div>
<p id="calibration" class="muted">__CALIBRATION__</p>
<h3>Timeline</h3><p class="muted">White ticks: annotated keyframes. Strip: accuracy against ground truth (red 0 % to green 100 %), grey where there is none.</p>
<p id="summary" class="muted"></p></aside>
</main>
<script id="data" type="application/json">__DATA__</script>
<script>
"use strict";
const D = JSON.parse(document.getElementById("data").textContent);
const F = D.frames, n = F.length;
const view = document.getElementById("view"), ctx = view.getContext("2d");
view.width = D.width; view.height = D.height;
const slider = document.getElementById("slider"), timeline = document.getElementById("timeline");
const opacity = document.getElementById("opacity"), threshold = document.getElementById("threshold");
const scratch = document.createElement("canvas"); scratch.width = D.width; scratch.height = D.height;
const sctx = scratch.getContext("2d", {willReadFrequently: true});
slider.max = n - 1;
let current = 0, mode = "labels", timer = null, drawn = 0;
const cache = new Map();
function image(uri) {
  if (!cache.has(uri)) cache.set(uri, new Promise((ok, fail) => { const im = new Image(); im.onload = () => ok(im); im.onerror = fail; im.src = uri; }));
  return cache.get(uri);
}
const RAMP = __RAMP__;  // confidence level (0..255) -> [r, g, b] of the colour scale
function confidenceLayer(conf) {
  sctx.clearRect(0, 0, D.width, D.height); sctx.drawImage(conf, 0, 0);
  const px = sctx.getImageData(0, 0, D.width, D.height), p = px.data;
  for (let i = 0; i < p.length; i += 4) {
    const c = RAMP[p[i]]; p[i + 3] = p[i] ? 255 : 0; p[i] = c[0]; p[i + 1] = c[1]; p[i + 2] = c[2];
  }
  sctx.putImageData(px, 0, 0);
}
function unsureLayer(conf, limit) {
  sctx.clearRect(0, 0, D.width, D.height); sctx.drawImage(conf, 0, 0);
  const px = sctx.getImageData(0, 0, D.width, D.height), p = px.data;
  let low = 0;
  for (let i = 0; i < p.length; i += 4) {
    const under = p[i] < limit; low += under;
    p[i] = 255; p[i + 1] = 0; p[i + 2] = 255; p[i + 3] = under ? 255 : 0;
  }
  sctx.putImageData(px, 0, 0);
  return low / (p.length / 4);
}
async function render(i) {
  const f = F[i], ticket = ++drawn;
  const base = await image(f.color);
  const layer = {labels: f.labels, confidence: f.confidence, truth: f.truth, unsure: f.confidence}[mode];
  const over = layer ? await image(layer) : null;
  if (ticket !== drawn) return;
  ctx.globalAlpha = 1; ctx.drawImage(base, 0, 0, D.width, D.height);
  let info = f.keyframe ? "annotated keyframe" : (f.labels ? "propagated" : "no labels yet");
  if (over) {
    ctx.globalAlpha = opacity.value / 100;
    if (mode === "unsure") { const share = unsureLayer(over, threshold.value * 2.55); ctx.drawImage(scratch, 0, 0); info += `, ${(100 * share).toFixed(1)} % under the threshold`; }
    else if (mode === "confidence") { confidenceLayer(over); ctx.drawImage(scratch, 0, 0); }
    else ctx.drawImage(over, 0, 0, D.width, D.height);
    ctx.globalAlpha = 1;
  } else if (mode !== "none") info += `, no ${mode === "truth" ? "ground truth" : mode} layer`;
  if (f.accuracy !== null && f.accuracy !== undefined) info += `, accuracy ${(100 * f.accuracy).toFixed(1)} %`;
  if (f.unlabelled !== null && f.unlabelled !== undefined) info += `, ${(100 * f.unlabelled).toFixed(1)} % unlabelled (no keyframe evidence)`;
  document.getElementById("frame-id").textContent = `frame ${f.id}`;
  document.getElementById("frame-info").textContent = info;
  document.getElementById("counter").textContent = `${i + 1} / ${n}`;
  document.body.dataset.frame = f.id;
  document.body.dataset.rendered = String(Number(document.body.dataset.rendered || 0) + 1);
}
function show(i) { current = Math.max(0, Math.min(n - 1, i)); slider.value = current; drawTimeline(); return render(current); }
function drawTimeline() {
  const w = timeline.width = timeline.clientWidth || 800, h = timeline.height, t = timeline.getContext("2d");
  t.fillStyle = "#111"; t.fillRect(0, 0, w, h);
  F.forEach((f, i) => {
    const x0 = Math.floor(i * w / n), x1 = Math.max(x0 + 1, Math.floor((i + 1) * w / n));
    const a = f.accuracy;
    t.fillStyle = (a === null || a === undefined) ? "#444" : `hsl(${Math.round(120 * a)},70%,45%)`;
    t.fillRect(x0, 18, x1 - x0, 14);
    if (f.keyframe) { t.fillStyle = "#fff"; t.fillRect(x0, 2, Math.max(2, x1 - x0), 14); }
  });
  t.fillStyle = "#5865f2"; t.fillRect(Math.floor((current + 0.5) * w / n) - 1, 0, 3, h);
}
function setMode(m) { mode = m; document.querySelectorAll("button[data-mode]").forEach(b => b.classList.toggle("on", b.dataset.mode === m)); render(current); }
function play(on) {
  if (timer) { clearInterval(timer); timer = null; }
  if (on) timer = setInterval(() => show(current + 1 < n ? current + 1 : 0), 1000 / Number(document.getElementById("fps").value));
  document.getElementById("play").innerHTML = timer ? "&#10073;&#10073; pause" : "&#9654; play";
}
function keyframe(step) {
  for (let i = current + step; i >= 0 && i < n; i += step) if (F[i].keyframe) return show(i);
}
slider.addEventListener("input", () => show(Number(slider.value)));
timeline.addEventListener("click", e => show(Math.floor(e.offsetX / timeline.clientWidth * n)));
document.getElementById("play").addEventListener("click", () => play(!timer));
document.getElementById("fps").addEventListener("change", () => timer && play(true));
opacity.addEventListener("input", () => render(current));
threshold.addEventListener("input", () => { document.getElementById("threshold-value").textContent = threshold.value + " %"; if (mode === "unsure") render(current); });
document.querySelectorAll("button[data-mode]").forEach(b => b.addEventListener("click", () => setMode(b.dataset.mode)));
document.addEventListener("keydown", e => {
  if (e.target.tagName === "SELECT") return;
  const step = e.shiftKey ? 10 : 1, keys = {l: "labels", c: "confidence", g: "truth", u: "unsure", o: "none"};
  if (e.key === "ArrowRight") show(current + step); else if (e.key === "ArrowLeft") show(current - step);
  else if (e.key === " ") play(!timer); else if (e.key === "Home") show(0); else if (e.key === "End") show(n - 1);
  else if (e.key === "k") keyframe(1); else if (e.key === "j") keyframe(-1);
  else if (e.key === "[" || e.key === "]") { opacity.value = Number(opacity.value) + (e.key === "]" ? 10 : -10); render(current); }
  else if (keys[e.key] && (keys[e.key] !== "truth" || D.has_truth)) setMode(keys[e.key]); else return;
  e.preventDefault();
});
document.getElementById("legend").innerHTML = D.classes.map(c => `<div><span class="sw" style="background:${c.color}"></span>${c.name.replace(/[<&]/g, "")}</div>`).join("");
const scored = F.filter(f => f.accuracy !== null && f.accuracy !== undefined);
document.getElementById("summary").textContent = `${n} frames, ${F.filter(f => f.keyframe).length} keyframes` +
  (scored.length ? `, mean accuracy ${(100 * scored.reduce((s, f) => s + f.accuracy, 0) / scored.length).toFixed(1)} % on ${scored.length} frames` : "");
document.getElementById("threshold-value").textContent = threshold.value + " %";
function checksum() { const p = ctx.getImageData(0, 0, D.width, D.height).data; let s = 0; for (let i = 0; i < p.length; i += 97) s = (s * 31 + p[i]) % 1000000007; return s; }
async function selftest() {
  const before = checksum(), id = document.body.dataset.frame;
  slider.value = String(n - 1); slider.dispatchEvent(new Event("input"));
  await render(current);
  const changed = document.body.dataset.frame !== id && checksum() !== before;
  document.body.dataset.selftest = changed ? "frame-changed" : "frame-unchanged";
}
const start = Number((location.hash.match(/frame=(\d+)/) || [0, 0])[1]);
setMode("labels");
show(start).then(() => { if (location.hash.includes("selftest")) selftest(); });
window.addEventListener("resize", drawTimeline);
</script></body></html>
"""  # noqa: E501

# The confidence colour scale: red (0) through yellow to green (1); stops of the ramp.
SCALE_STOPS = ((0.0, (215, 48, 39)), (0.5, (254, 224, 60)), (1.0, (26, 152, 80)))


def ramp(levels: int = 256) -> list[list[int]]:
    """[r, g, b] of each confidence level, linear between SCALE_STOPS (the page colours the
    confidence layer with it, and its legend is the same gradient)."""
    out = []
    for level in range(levels):
        x = level / (levels - 1)
        for (x0, c0), (x1, c1) in zip(SCALE_STOPS, SCALE_STOPS[1:]):
            if x <= x1:
                t = (x - x0) / (x1 - x0)
                out.append([round(a + t * (b - a)) for a, b in zip(c0, c1)])
                break
    return out


SCALE_CSS = ",".join(f"rgb{tuple(color)} {round(100 * x)}%" for x, color in SCALE_STOPS)

TRUTH_BUTTON = '<button data-mode="truth" title="g">ground truth</button>'
"""The ground-truth view's button, on the page only where a frame has ground truth."""
