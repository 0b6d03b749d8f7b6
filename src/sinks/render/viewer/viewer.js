// jam's timeline viewer: draws the inline JSON of `jam::render::motion::render_html` as SVG.
// No framework, nothing fetched. The view state (frame, modes shown) lives in the URL fragment,
// `#t=35&modes=0,2`; zoom with the wheel, pan by dragging, double-click to reset the view.
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("jam-data").textContent);
  const S = data.style;
  const W = data.width, H = data.height, N = data.times.length;
  const SVG_NS = "http://www.w3.org/2000/svg";
  const KINDS = ["agent 0", "agent 1", "other agents"];
  const TRAIL = [200, 200, 10]; // frames of trail behind agent 0, agent 1, others
  const MIN_BOX_PX = [10, 10, 4];
  const AHEAD = 0.4; // opacity share of the part of a mode not yet reached

  const state = { t: 0, modes: new Set(data.modes_on), playing: false };
  const view = { cx: data.centre[0], cy: data.centre[1], k: data.ppm };

  // ---- page -------------------------------------------------------------------------------
  const root = document.getElementById("jam-viewer");
  root.innerHTML =
    '<div class="jam-main">' +
    '<svg id="jam-svg" xmlns="' + SVG_NS + '" width="' + W + '" height="' + H + '">' +
    '<rect width="100%" height="100%" fill="' + S.background + '"/>' +
    '<g id="jam-map"></g><g id="jam-frame"></g><g id="jam-scale"></g></svg>' +
    '<div class="jam-controls"><button id="jam-play" type="button">play</button>' +
    '<input id="jam-time" type="range" min="0" max="' + (N - 1) + '" step="1" value="0">' +
    '<span id="jam-clock"></span></div></div>' +
    '<aside class="jam-side"><h1 id="jam-title"></h1><div id="jam-legend"></div>' +
    '<div id="jam-modes"></div><p class="jam-help">wheel: zoom · drag: pan · ' +
    'double-click: reset · space: play</p></aside>' +
    '<div id="jam-tip" class="jam-tip" hidden></div>';
  const $ = (id) => document.getElementById(id);
  const svg = $("jam-svg"), slider = $("jam-time"), tip = $("jam-tip");
  $("jam-title").textContent = data.title || "";

  // ---- geometry ---------------------------------------------------------------------------
  const px = (x, y) => [W / 2 + (x - view.cx) * view.k, H / 2 - (y - view.cy) * view.k];
  const f1 = (v) => Math.round(v * 10) / 10;
  function pathD(flat, closed) {
    let d = "";
    for (let i = 0; i + 1 < flat.length; i += 2) {
      const p = px(flat[i], flat[i + 1]);
      d += (i ? "L" : "M") + f1(p[0]) + " " + f1(p[1]);
    }
    return closed ? d + "Z" : d;
  }
  const esc = (s) => String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/"/g, "&quot;");
  const line = (flat, colour, width, opacity, dash) =>
    flat.length < 4 ? "" :
    '<path d="' + pathD(flat) + '" fill="none" stroke="' + colour + '" stroke-width="' + width +
    '" stroke-opacity="' + opacity + '" stroke-linecap="round" stroke-linejoin="round"' +
    (dash ? ' stroke-dasharray="' + dash + '"' : "") + "/>";
  const disc = (x, y, r, colour, opacity) => {
    const p = px(x, y);
    return '<circle cx="' + f1(p[0]) + '" cy="' + f1(p[1]) + '" r="' + r + '" fill="' + colour +
      '" fill-opacity="' + opacity + '"/>';
  };

  // ---- the static map ---------------------------------------------------------------------
  function drawMap() {
    let out = "";
    for (const f of data.map) {
      if (f.f) {
        out += '<path d="' + pathD(f.p, true) + '" fill="' + f.c + '" fill-opacity="0.18" stroke="' +
          f.c + '" stroke-width="1"/>';
      } else {
        out += line(f.p, f.c, f.w, 1, f.d ? "6 6" : "");
      }
    }
    for (let i = 0; i + 1 < data.stops.length; i += 2) {
      out += octagon(data.stops[i], data.stops[i + 1], 7, "#ffffff") +
        octagon(data.stops[i], data.stops[i + 1], 5.5, S.stop_sign);
    }
    $("jam-map").innerHTML = out;
    drawScale();
  }
  function octagon(x, y, r, colour) {
    const c = px(x, y);
    const pts = [];
    for (let i = 0; i < 8; i++) {
      const a = Math.PI / 8 * (2 * i + 1);
      pts.push(f1(c[0] + r * Math.cos(a)) + "," + f1(c[1] + r * Math.sin(a)));
    }
    return '<polygon points="' + pts.join(" ") + '" fill="' + colour + '"/>';
  }
  function drawScale() {
    const metres = [500, 200, 100, 50, 20, 10, 5, 2, 1, 0.5, 0.2].find((m) => m * view.k <= 120) || 0.1;
    const len = Math.round(metres * view.k), x0 = 16, y = H - 20;
    $("jam-scale").innerHTML =
      '<rect x="' + (x0 - 6) + '" y="' + (y - 12) + '" width="' + (len + 60) + '" height="24" fill="#ffffff" fill-opacity="0.85"/>' +
      '<path d="M' + x0 + " " + y + "h" + len + "M" + x0 + " " + (y - 5) + "v10M" + (x0 + len) + " " +
      (y - 5) + 'v10" stroke="' + S.text + '" stroke-width="2" fill="none"/>' +
      '<text x="' + (x0 + len + 8) + '" y="' + (y + 5) + '" fill="' + S.text + '">' + metres + " m</text>";
  }

  // ---- one frame --------------------------------------------------------------------------
  function agentBox(track, s, index) {
    const role = track.role, alpha = s[6] ? 1 : 0.35;
    const min = MIN_BOX_PX[role] / view.k;
    const hl = Math.max(s[3], min) / 2, hw = Math.max(s[4], min) / 2;
    const h = s[2] / 100, c = Math.cos(h), sn = Math.sin(h);
    const at = (a, b) => px(s[0] + c * a - sn * b, s[1] + sn * a + c * b);
    const poly = (pts) => pts.map((p) => f1(p[0]) + "," + f1(p[1])).join(" ");
    let out = '<g class="jam-agent" data-track="' + index + '" opacity="' + alpha + '">';
    if (role < 2) {
      const g = 2 / view.k;
      out += '<polygon points="' + poly([at(hl + g, hw + g), at(-hl - g, hw + g), at(-hl - g, -hw - g), at(hl + g, -hw - g)]) +
        '" fill="#ffffff"/>';
    }
    out += '<polygon points="' + poly([at(hl, hw), at(-hl, hw), at(-hl, -hw), at(hl, -hw)]) + '" fill="' +
      S.agents[role] + '" stroke="' + S.outlines[role] + '" stroke-width="1"/>';
    if (2 * hl * view.k >= 10) {
      out += '<polygon points="' + poly([at(hl * 0.9, 0), at(hl * 0.4, hw * 0.6), at(hl * 0.4, -hw * 0.6)]) +
        '" fill="#ffffff" fill-opacity="0.75"/>';
    }
    return out + "</g>";
  }
  function trail(track, t) {
    const flat = [];
    for (let f = Math.max(0, t - TRAIL[track.role]); f <= t; f++) {
      const s = track.s[f];
      if (s && s[6]) flat.push(s[0], s[1]);
    }
    return track.role < 2 ? line(flat, S.agents[track.role], 3, 0.6) : line(flat, S.agents[2], 1, 0.8);
  }
  function prediction(p, elapsed) {
    const fallback = p.fallback !== null;
    const pmax = Math.max(0, ...p.modes.map((m) => m.p));
    let out = "";
    for (let rank = p.modes.length - 1; rank >= 0; rank--) {
      if (!fallback && !state.modes.has(rank)) continue;
      const m = p.modes[rank];
      const opacity = fallback ? 0.9 : 0.25 + 0.75 * Math.min(1, Math.max(0, pmax > 0 ? m.p / pmax : 1));
      const dash = fallback ? "6 5" : "";
      let g = '<g class="jam-mode" data-mode="' + rank + '">';
      for (let a = 0; a < 2; a++) {
        const pts = m.a[a];
        if (pts.length < 2) continue;
        const colour = fallback ? S.fallback : S.modes[rank % S.modes.length][a];
        const path = [p.origin[2 * a], p.origin[2 * a + 1]].concat(pts);
        const n = pts.length / 2, split = Math.min(elapsed, n);
        const endX = pts[pts.length - 2], endY = pts[pts.length - 1];
        if (split === 0) {
          g += line(path, colour, 2, opacity, dash) + disc(endX, endY, 4, colour, opacity);
          continue;
        }
        g += line(path.slice(2 * split), colour, 2, opacity * AHEAD, dash) +
          disc(endX, endY, 3, colour, opacity * AHEAD) +
          line(path.slice(0, 2 * split + 2), colour, 3, opacity, dash);
        const hx = pts[2 * split - 2], hy = pts[2 * split - 1];
        g += disc(hx, hy, 7, "#ffffff", 1) + disc(hx, hy, 5, colour, 1);
      }
      out += g + "</g>";
    }
    return out;
  }
  function drawFrame() {
    const t = state.t;
    let out = "";
    const sig = data.signals[t];
    for (let i = 0; i + 3 < sig.length; i += 4) {
      const c = px(sig[i], sig[i + 1]), colour = S.signals[sig[i + 2]];
      if (sig[i + 3]) {
        const tri = (r) => [[c[0], c[1] - r], [c[0] - r, c[1] + r], [c[0] + r, c[1] + r]].map((q) => f1(q[0]) + "," + f1(q[1])).join(" ");
        out += '<polygon points="' + tri(7) + '" fill="#282828"/><polygon points="' + tri(5) + '" fill="' + colour + '"/>';
      } else {
        out += '<circle cx="' + f1(c[0]) + '" cy="' + f1(c[1]) + '" r="6" fill="#282828"/><circle cx="' + f1(c[0]) +
          '" cy="' + f1(c[1]) + '" r="4" fill="' + colour + '"/>';
      }
    }
    const present = [];
    data.tracks.forEach((track, i) => { if (track.s[t]) present.push(i); });
    for (const i of present) {
      const track = data.tracks[i];
      if (track.role === 2) out += trail(track, t) + agentBox(track, track.s[t], i);
    }
    const shown = data.shown[t].map(([pi, elapsed]) => [data.predictions[pi], elapsed]);
    for (const [p] of shown) {
      for (let a = 0; a < 2; a++) {
        if (p.gt[a].length) out += line([p.origin[2 * a], p.origin[2 * a + 1]].concat(p.gt[a]), S.ground_truth, 2, 1, "7 5");
      }
    }
    for (const [p, elapsed] of shown) out += prediction(p, elapsed);
    for (const i of present) if (data.tracks[i].role < 2) out += trail(data.tracks[i], t);
    for (const i of present) {
      const track = data.tracks[i];
      if (track.role < 2) out += agentBox(track, track.s[t], i);
    }
    $("jam-frame").innerHTML = out;
    slider.value = String(t);
    let clock = "t = " + data.times[t].toFixed(1) + " s";
    if (shown.length && shown[0][0].issued !== t) clock += " (predicted at " + data.times[shown[0][0].issued].toFixed(1) + " s)";
    $("jam-clock").textContent = clock;
    drawLegend(shown);
  }

  // ---- legend and mode toggles ------------------------------------------------------------
  function drawLegend(shown) {
    const t = state.t;
    let out = "";
    [0, 1, 2].forEach((role) => {
      if (data.tracks.some((tr) => tr.role === role && tr.s[t])) {
        out += '<div><span class="jam-box" style="background:' + S.agents[role] + '"></span>' + KINDS[role] + "</div>";
      }
    });
    if (shown.some(([p]) => p.gt[0].length || p.gt[1].length)) {
      out += '<div><span class="jam-dash" style="border-color:' + S.ground_truth + '"></span>logged future</div>';
    }
    if (data.stops.length) {
      out += '<div><span class="jam-stop" style="background:' + S.stop_sign + '"></span>stop sign</div>';
    }
    if (data.signals[t].length) {
      out += "<div>" + [0, 1, 2].map((i) => '<span class="jam-light" style="background:' + S.signals[i] + '"></span>').join("") +
        "light: stop/caution/go</div>";
    }
    for (const [p] of shown) {
      if (p.fallback !== null) {
        out += '<div><span class="jam-dash" style="border-color:' + S.fallback + '"></span>fallback: ' + esc(p.fallback) + "</div>";
      }
    }
    $("jam-legend").innerHTML = out;
    const network = shown.map(([p]) => p).find((p) => p.fallback === null) ||
      data.predictions.find((p) => p.fallback === null);
    const modes = network ? network.modes : [];
    const box = $("jam-modes");
    if (box.childElementCount !== modes.length) {
      box.innerHTML = modes.map((m, rank) =>
        '<label><input type="checkbox" data-mode="' + rank + '"><span class="jam-swatch" style="background:linear-gradient(' +
        S.modes[rank % S.modes.length][0] + " 50%," + S.modes[rank % S.modes.length][1] + ' 50%)"></span>' +
        '<span class="jam-p"></span></label>').join("");
    }
    box.querySelectorAll("label").forEach((label, rank) => {
      label.querySelector("input").checked = state.modes.has(rank);
      label.querySelector(".jam-p").textContent = "mode " + rank + "  p = " + modes[rank].p.toFixed(3);
    });
  }

  // ---- state and the URL fragment ---------------------------------------------------------
  function readHash() {
    const q = new URLSearchParams(location.hash.slice(1));
    if (q.has("t")) {
      const t = parseInt(q.get("t"), 10);
      if (Number.isFinite(t)) state.t = Math.min(N - 1, Math.max(0, t));
    }
    if (q.has("modes")) {
      state.modes = new Set(q.get("modes").split(",").filter((s) => s !== "").map(Number).filter(Number.isInteger));
    }
  }
  function writeHash() {
    const modes = Array.from(state.modes).sort((a, b) => a - b).join(",");
    try {
      history.replaceState(null, "", "#t=" + state.t + "&modes=" + modes);
    } catch (e) {
      // A sandboxed frame (a notebook's iframe) may not own its URL: the view still works.
    }
  }
  function setTime(t) {
    state.t = Math.min(N - 1, Math.max(0, t | 0));
    drawFrame();
    writeHash();
  }
  function setPlaying(on) {
    state.playing = on;
    $("jam-play").textContent = on ? "pause" : "play";
    clearInterval(state.timer);
    if (on) state.timer = setInterval(() => setTime(state.t + 1 < N ? state.t + 1 : 0), 1000 / data.fps);
  }

  slider.addEventListener("input", () => setTime(Number(slider.value)));
  $("jam-play").addEventListener("click", () => setPlaying(!state.playing));
  $("jam-modes").addEventListener("change", (e) => {
    const rank = Number(e.target.dataset.mode);
    if (e.target.checked) state.modes.add(rank); else state.modes.delete(rank);
    drawFrame();
    writeHash();
  });
  window.addEventListener("hashchange", () => { readHash(); drawFrame(); });
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement && e.target.type === "checkbox") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!state.playing); }
    if (e.key === "ArrowRight") setTime(state.t + 1);
    if (e.key === "ArrowLeft") setTime(state.t - 1);
  });

  // ---- zoom, pan, hover -------------------------------------------------------------------
  function redraw() { drawMap(); drawFrame(); }
  svg.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = svg.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
    const x = view.cx + (mx - W / 2) / view.k, y = view.cy - (my - H / 2) / view.k;
    view.k = Math.min(200, Math.max(0.2, view.k * Math.pow(1.15, -e.deltaY / 100)));
    view.cx = x - (mx - W / 2) / view.k;
    view.cy = y + (my - H / 2) / view.k;
    redraw();
  }, { passive: false });
  let drag = null;
  svg.addEventListener("pointerdown", (e) => {
    drag = [e.clientX, e.clientY];
    try { svg.setPointerCapture(e.pointerId); } catch (err) { /* not an active pointer */ }
  });
  svg.addEventListener("pointerup", () => { drag = null; });
  svg.addEventListener("pointermove", (e) => {
    if (drag) {
      view.cx -= (e.clientX - drag[0]) / view.k;
      view.cy += (e.clientY - drag[1]) / view.k;
      drag = [e.clientX, e.clientY];
      redraw();
      return;
    }
    const g = e.target.closest ? e.target.closest(".jam-agent") : null;
    if (!g) { tip.hidden = true; return; }
    const track = data.tracks[Number(g.dataset.track)], s = track.s[state.t];
    tip.textContent = "track " + (track.id === null ? "(none)" : track.id) + " · " + track.kind + " · " +
      (s ? s[5].toFixed(1) : "?") + " m/s" + (s && !s[6] ? " (last seen)" : "");
    tip.style.left = e.pageX + 12 + "px";
    tip.style.top = e.pageY + 12 + "px";
    tip.hidden = false;
  });
  svg.addEventListener("pointerleave", () => { tip.hidden = true; });
  svg.addEventListener("dblclick", () => {
    view.cx = data.centre[0]; view.cy = data.centre[1]; view.k = data.ppm;
    redraw();
  });

  readHash();
  redraw();
  window.jamViewer = { state: state, view: view, setTime: setTime, project: px };
})();
