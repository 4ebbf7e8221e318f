// morphcut's viewer: draws the embedded scene (see src/export/viewer/scene.rs) and lets the
// reader turn it, move along its folding path and play the snap. Nothing here computes the
// model: positions, energies, forces, fold angles and stretches are all morphcut's.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("morphcut-data").textContent);
  const body = document.body;
  const view = document.getElementById("view");
  const slider = document.getElementById("slider");
  const playButton = document.getElementById("play");
  const readout = document.getElementById("readout");
  const charts = {
    energy: { canvas: document.getElementById("energy"), title: "energy U (N*mm)", pick: (f) => f.energy },
    force: { canvas: document.getElementById("force"), title: "force along the length (N)", pick: (f) => f.force },
  };
  const FILL = [["#cfe3f7", "#7d9fc4"], ["#f7ecc4", "#c4ac62"]]; // [family][inner, outer]
  const COVER = "rgba(150, 195, 215, 0.55)";
  const DECOR = "#e9b98a";
  const VALLEY = "#1f5fd6";
  const MOUNTAIN = "#d62f1f";
  const FLAT = "#888888";
  const SLACK = "#9a9a9a";
  const LIGHT = normalize([0.35, -0.45, 0.82]);
  const MARK_COLOR = { stable: "#1a7f37", barrier: "#b35900", psi_max: "#555555", jump: "#7a2fb0", crossing: "#c62828" };
  const PLAY_MS_PER_FRAME = 12; // up to the barrier
  const SNAP_MS_PER_FRAME = 3; // past it: the snap
  const DEFAULT_CAMERA = { yaw: -0.65, pitch: 0.95, zoom: 1, pan: [0, 0] };

  const state = { path: 0, at: 0, camera: { ...DEFAULT_CAMERA, pan: [0, 0] }, playing: null, bounds: null };
  let maxStretch = 1;
  for (const frame of data.frames) for (const s of frame.stretch) maxStretch = Math.max(maxStretch, s);

  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, k) { return [a[0] * k, a[1] * k, a[2] * k]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function normalize(a) { const n = Math.hypot(a[0], a[1], a[2]) || 1; return scale(a, 1 / n); }

  function path() { return data.paths[state.path]; }
  function frame() { return data.frames[path().frames[state.at]]; }

  // The bounding sphere of a path's frames: the camera looks at its centre, so the picture
  // stays put while the slider moves.
  function pathBounds(p) {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (const k of p.frames) for (const q of data.frames[k].points) for (let i = 0; i < 3; i++) {
      lo[i] = Math.min(lo[i], q[i]); hi[i] = Math.max(hi[i], q[i]);
    }
    return { centre: scale(add(lo, hi), 0.5), radius: Math.max(1e-6, 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2])) };
  }

  // Camera axes: yaw about z, then pitch about the screen's horizontal.
  function cameraAxes() {
    const { yaw, pitch } = state.camera;
    const right = [Math.cos(yaw), Math.sin(yaw), 0];
    const forward = [-Math.sin(yaw), Math.cos(yaw), 0];
    const up = add(scale(forward, Math.cos(pitch)), [0, 0, Math.sin(pitch)]);
    const toViewer = add(scale(forward, -Math.sin(pitch)), [0, 0, Math.cos(pitch)]);
    return { right, up, toViewer };
  }

  function projector(width, height) {
    const axes = cameraAxes();
    const { centre, radius } = state.bounds;
    const k = (0.46 * Math.min(width, height) / radius) * state.camera.zoom;
    return (p) => {
      const d = sub(p, centre);
      return [width / 2 + state.camera.pan[0] + k * dot(d, axes.right),
        height / 2 + state.camera.pan[1] - k * dot(d, axes.up),
        dot(d, axes.toViewer)];
    };
  }

  function shade(hex, light) {
    const n = parseInt(hex.slice(1), 16);
    const c = [(n >> 16) & 255, (n >> 8) & 255, n & 255].map((v) => Math.round(v * light));
    return `rgb(${c[0]},${c[1]},${c[2]})`;
  }

  // A slab on a face: the outline `corners` (fractions of the face's two creases) between
  // offsets `from` and `to` along the face's inner normal.
  function slab(items, p, n, corners, from, to, fill, project) {
    const at = (c, offset) => add(add(add(p[0], scale(sub(p[1], p[0]), c[0])), scale(sub(p[3], p[0]), c[1])), scale(n, offset));
    const bottom = corners.map((c) => at(c, from));
    const top = corners.map((c) => at(c, to));
    const polygons = [bottom, top];
    for (let i = 0; i < corners.length; i++) {
      const j = (i + 1) % corners.length;
      polygons.push([bottom[i], bottom[j], top[j], top[i]]);
    }
    for (const poly of polygons) {
      const q = poly.map(project);
      items.push({ kind: "poly", pts: q, depth: q.reduce((s, v) => s + v[2], 0) / q.length, fill, stroke: "rgba(60,60,60,0.35)" });
    }
  }

  function scene(width, height) {
    const f = frame();
    const project = projector(width, height);
    const toViewer = cameraAxes().toViewer;
    const items = [];
    const projected = f.points.map(project);
    // Lines are drawn above the faces and layers they lie among.
    const stack = data.layers ? data.layers.base / 2 + data.layers.adhesive + Math.max(data.layers.cover, data.layers.decor) : 0;
    const lift = stack + 1e-3 * state.bounds.radius;
    data.faces.forEach((face) => {
      const p = face.vertices.map((v) => f.points[v]);
      const n = normalize(cross(sub(p[1], p[0]), sub(p[p.length - 1], p[0]))); // towards the inner face
      const seenFace = dot(n, toViewer) >= 0 ? 0 : 1; // 0: inner, 1: outer
      const light = 0.55 + 0.45 * Math.abs(dot(n, LIGHT));
      const q = face.vertices.map((v) => projected[v]);
      const edge = face.cover ? "rgba(40,40,40,0.5)" : shade(FILL[face.family][seenFace], light * 0.8);
      items.push({ kind: "poly", pts: q, depth: q.reduce((s, v) => s + v[2], 0) / q.length, fill: shade(FILL[face.family][seenFace], light), stroke: edge });
      if (data.layers && face.cover) {
        const base = data.layers.base / 2 + data.layers.adhesive;
        slab(items, p, n, face.cover, -base, -base - data.layers.cover, COVER, project);
      }
      if (data.layers && face.decor) {
        const base = data.layers.base / 2 + data.layers.adhesive;
        slab(items, p, n, face.decor, base, base + data.layers.decor, DECOR, project);
      }
    });
    data.creases.forEach((edge, k) => {
      const a = projected[edge[0]], b = projected[edge[1]];
      const fold = f.folds[k];
      items.push({ kind: "line", a, b, depth: Math.max(a[2], b[2]) + lift, color: fold > 0 ? VALLEY : fold < 0 ? MOUNTAIN : FLAT, width: 2 });
    });
    data.strings.forEach((string, k) => {
      const a = projected[string.anchors[0]], b = projected[string.anchors[1]];
      const stretch = f.stretch[k];
      let color = SLACK;
      if (stretch > 1) {
        const t = maxStretch > 1 ? Math.min(1, (stretch - 1) / (maxStretch - 1)) : 1;
        color = `rgb(${Math.round(235 - 95 * t)},${Math.round(150 - 120 * t)},${Math.round(40 - 10 * t)})`;
      }
      items.push({ kind: "line", a, b, depth: Math.max(a[2], b[2]) + lift, color, width: 2.5 });
    });
    items.sort((u, v) => u.depth - v.depth); // far (small toward-viewer depth) first
    return items;
  }

  function sizeCanvas(canvas) {
    const ratio = window.devicePixelRatio || 1;
    const w = canvas.clientWidth || canvas.width, h = canvas.clientHeight || canvas.height;
    if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
      canvas.width = Math.round(w * ratio);
      canvas.height = Math.round(h * ratio);
    }
    const ctx = canvas.getContext("2d");
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    return { ctx, w, h };
  }

  function drawView() {
    const { ctx, w, h } = sizeCanvas(view);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, w, h);
    ctx.lineJoin = "round";
    for (const item of scene(w, h)) {
      if (item.kind === "poly") {
        ctx.beginPath();
        ctx.moveTo(item.pts[0][0], item.pts[0][1]);
        for (let i = 1; i < item.pts.length; i++) ctx.lineTo(item.pts[i][0], item.pts[i][1]);
        ctx.closePath();
        ctx.fillStyle = item.fill;
        ctx.fill();
        ctx.strokeStyle = item.stroke;
        ctx.lineWidth = 0.75;
        ctx.stroke();
      } else {
        ctx.beginPath();
        ctx.moveTo(item.a[0], item.a[1]);
        ctx.lineTo(item.b[0], item.b[1]);
        ctx.strokeStyle = item.color;
        ctx.lineWidth = item.width;
        ctx.stroke();
      }
    }
  }

  function niceTicks(lo, hi, count) {
    const step0 = (hi - lo) / count;
    const mag = Math.pow(10, Math.floor(Math.log10(step0)));
    const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || step0;
    const ticks = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) ticks.push(v);
    return { ticks, step };
  }

  function format(v, step) {
    const decimals = Math.max(0, Math.min(6, -Math.floor(Math.log10(step))));
    return v.toFixed(decimals);
  }

  // A chart of one quantity against the length along the current path, with the current
  // frame's marker; returns where things went, for clicks.
  function drawChart(chart) {
    const { ctx, w, h } = sizeCanvas(chart.canvas);
    const margin = { left: 58, right: 10, top: 20, bottom: 34 };
    const frames = path().frames.map((k) => data.frames[k]);
    const xs = frames.map((f) => f.length);
    const ys = frames.map(chart.pick);
    const finite = ys.filter((y) => y !== null && Number.isFinite(y));
    let [x0, x1] = [Math.min(...xs), Math.max(...xs)];
    let [y0, y1] = finite.length ? [Math.min(...finite), Math.max(...finite)] : [0, 1];
    if (x1 - x0 < 1e-9) { x0 -= 1; x1 += 1; }
    if (y1 - y0 < 1e-9) { y0 -= 1; y1 += 1; }
    const pad = 0.06 * (y1 - y0);
    y0 -= pad; y1 += pad;
    const X = (x) => margin.left + ((x - x0) / (x1 - x0)) * (w - margin.left - margin.right);
    const Y = (y) => h - margin.bottom - ((y - y0) / (y1 - y0)) * (h - margin.top - margin.bottom);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, w, h);
    ctx.font = "11px sans-serif";
    ctx.fillStyle = "#222";
    ctx.strokeStyle = "#ddd";
    ctx.lineWidth = 1;
    const xt = niceTicks(x0, x1, 5), yt = niceTicks(y0, y1, 4);
    ctx.textAlign = "center";
    for (const v of xt.ticks) {
      ctx.beginPath(); ctx.moveTo(X(v), margin.top); ctx.lineTo(X(v), h - margin.bottom); ctx.stroke();
      ctx.fillText(format(v, xt.step), X(v), h - margin.bottom + 13);
    }
    ctx.textAlign = "right";
    for (const v of yt.ticks) {
      ctx.beginPath(); ctx.moveTo(margin.left, Y(v)); ctx.lineTo(w - margin.right, Y(v)); ctx.stroke();
      ctx.fillText(format(v, yt.step), margin.left - 4, Y(v) + 4);
    }
    ctx.textAlign = "center";
    ctx.fillText(data.length_axis, margin.left + (w - margin.left - margin.right) / 2, h - 6);
    ctx.textAlign = "left";
    ctx.fillText(chart.title, margin.left, 13);
    ctx.strokeStyle = "#222";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    let pen = false;
    frames.forEach((f, i) => {
      const y = ys[i];
      if (y === null || !Number.isFinite(y)) { pen = false; return; }
      if (pen) ctx.lineTo(X(xs[i]), Y(y)); else ctx.moveTo(X(xs[i]), Y(y));
      pen = true;
    });
    ctx.stroke();
    const placed = [];
    for (const mark of path().marks) {
      const y = ys[mark.at];
      if (y === null || !Number.isFinite(y)) continue;
      const px = X(xs[mark.at]), py = Y(y);
      ctx.fillStyle = MARK_COLOR[mark.kind] || "#555";
      ctx.beginPath();
      if (mark.kind === "stable") ctx.arc(px, py, 4.5, 0, 2 * Math.PI);
      else { ctx.moveTo(px, py - 5.5); ctx.lineTo(px + 5, py + 4); ctx.lineTo(px - 5, py + 4); ctx.closePath(); }
      ctx.fill();
      placed.push({ mark, x: px, y: py });
    }
    const yNow = ys[state.at];
    let marker = null;
    if (yNow !== null && Number.isFinite(yNow)) {
      marker = [X(xs[state.at]), Y(yNow)];
      ctx.strokeStyle = "#c00";
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(marker[0], marker[1], 7, 0, 2 * Math.PI);
      ctx.stroke();
    }
    chart.canvas.dataset.markerX = marker ? marker[0].toFixed(2) : "";
    chart.canvas.dataset.markerY = marker ? marker[1].toFixed(2) : "";
    chart.placed = placed;
    chart.points = frames.map((f, i) => (ys[i] === null || !Number.isFinite(ys[i]) ? null : [X(xs[i]), Y(ys[i])]));
  }

  function drawReadout() {
    const f = frame();
    const mark = path().marks.find((m) => m.at === state.at);
    const force = f.force === null ? "not defined (the length is stationary)" : `${f.force.toFixed(4)} N`;
    const parts = data.parts.length ? ` (${data.parts.map((name, k) => `${name} ${f.parts[k].toFixed(4)}`).join(", ")})` : "";
    readout.textContent = `L = ${f.length.toFixed(3)} mm, W = ${f.width.toFixed(3)} mm, U = ${f.energy.toFixed(4)} N*mm${parts}, force ${force}` + (mark ? ` | ${mark.label}` : "");
  }

  function draw() {
    drawView();
    drawChart(charts.energy);
    drawChart(charts.force);
    drawReadout();
    slider.value = String(state.at);
    body.dataset.path = String(state.path);
    body.dataset.frame = String(state.at);
    const mark = path().marks.find((m) => m.at === state.at);
    body.dataset.mark = mark ? mark.kind : "";
    for (const button of document.querySelectorAll("#paths button")) {
      button.classList.toggle("current", Number(button.dataset.path) === state.path);
    }
  }

  function setFrame(at) {
    state.at = Math.max(0, Math.min(path().frames.length - 1, at));
    draw();
  }

  function setPath(k, at) {
    stop();
    state.path = k;
    state.bounds = pathBounds(path());
    slider.max = String(path().frames.length - 1);
    listMarks();
    setFrame(at === undefined ? path().frames.length - 1 : at);
  }

  function stop() {
    if (state.playing !== null) cancelAnimationFrame(state.playing);
    state.playing = null;
    playButton.textContent = "\u25B6 play";
    if (body.dataset.state === "playing") body.dataset.state = "idle";
  }

  // The stable state the snap lands in from frame `at`: the last one after it on the path.
  function landing(at) {
    const ahead = path().marks.filter((m) => m.kind === "stable" && m.at > at);
    return ahead.length ? ahead[ahead.length - 1].at : path().frames.length - 1;
  }

  // Runs from where the slider is (or from the start, where no stable state lies ahead) to the
  // stable state it snaps into: slowly up to the barrier, then fast: the snap.
  function play() {
    if (state.playing !== null) { stop(); return; }
    if (landing(state.at) <= state.at || state.at >= path().frames.length - 1) setFrame(0);
    const end = landing(state.at);
    const barrier = path().marks.find((m) => m.kind === "barrier");
    const snapFrom = barrier ? barrier.at : end;
    body.dataset.state = "playing";
    playButton.textContent = "\u275A\u275A pause";
    let previous = performance.now();
    let carry = 0;
    const step = (now) => {
      carry += now - previous;
      previous = now;
      let at = state.at;
      while (at < end) {
        const cost = at < snapFrom ? PLAY_MS_PER_FRAME : SNAP_MS_PER_FRAME;
        if (carry < cost) break;
        carry -= cost;
        at += 1;
      }
      setFrame(at);
      if (at >= end) {
        stop();
        body.dataset.state = "done";
        return;
      }
      state.playing = requestAnimationFrame(step);
    };
    state.playing = requestAnimationFrame(step);
  }

  function listMarks() {
    const holder = document.getElementById("marks");
    holder.replaceChildren();
    for (const mark of path().marks) {
      const button = document.createElement("button");
      button.type = "button";
      button.textContent = mark.label;
      button.dataset.kind = mark.kind;
      button.dataset.at = String(mark.at);
      button.addEventListener("click", () => { stop(); setFrame(mark.at); });
      holder.appendChild(button);
    }
  }

  function listPaths() {
    const holder = document.getElementById("paths");
    const title = document.getElementById("paths-title");
    if (data.paths.length < 2) { holder.hidden = true; title.hidden = true; return; }
    data.paths.forEach((p, k) => {
      const button = document.createElement("button");
      button.type = "button";
      button.textContent = p.name;
      button.dataset.path = String(k);
      button.addEventListener("click", () => setPath(k));
      holder.appendChild(button);
    });
  }

  // Orbit with one pointer, pan with the right button, shift or two pointers, zoom with the
  // wheel or a pinch.
  function bindCamera() {
    const pointers = new Map();
    let last = null;
    const spread = () => {
      const p = [...pointers.values()];
      return p.length < 2 ? null : { d: Math.hypot(p[0].x - p[1].x, p[0].y - p[1].y), x: (p[0].x + p[1].x) / 2, y: (p[0].y + p[1].y) / 2 };
    };
    view.addEventListener("contextmenu", (e) => e.preventDefault());
    view.addEventListener("pointerdown", (e) => {
      view.setPointerCapture(e.pointerId);
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey });
      last = spread();
    });
    view.addEventListener("pointermove", (e) => {
      const p = pointers.get(e.pointerId);
      if (!p) return;
      const dx = e.clientX - p.x, dy = e.clientY - p.y;
      p.x = e.clientX; p.y = e.clientY;
      const camera = state.camera;
      if (pointers.size >= 2) {
        const now = spread();
        if (last && now && last.d > 0) {
          camera.zoom = Math.min(40, Math.max(0.1, camera.zoom * (now.d / last.d)));
          camera.pan = [camera.pan[0] + (now.x - last.x), camera.pan[1] + (now.y - last.y)];
        }
        last = now;
      } else if (p.pan) {
        camera.pan = [camera.pan[0] + dx, camera.pan[1] + dy];
      } else {
        camera.yaw -= 0.01 * dx;
        camera.pitch = Math.min(Math.PI, Math.max(0, camera.pitch - 0.01 * dy));
      }
      drawView();
    });
    const release = (e) => { pointers.delete(e.pointerId); last = spread(); };
    view.addEventListener("pointerup", release);
    view.addEventListener("pointercancel", release);
    view.addEventListener("wheel", (e) => {
      e.preventDefault();
      state.camera.zoom = Math.min(40, Math.max(0.1, state.camera.zoom * Math.exp(-0.0015 * e.deltaY)));
      drawView();
    }, { passive: false });
    document.getElementById("reset-view").addEventListener("click", () => {
      state.camera = { ...DEFAULT_CAMERA, pan: [0, 0] };
      drawView();
    });
  }

  // A click on a chart goes to the mark under it, or else to the nearest point of the curve.
  function bindCharts() {
    for (const chart of Object.values(charts)) {
      chart.canvas.addEventListener("click", (e) => {
        const box = chart.canvas.getBoundingClientRect();
        const x = e.clientX - box.left, y = e.clientY - box.top;
        const hit = (chart.placed || []).find((m) => Math.hypot(m.x - x, m.y - y) <= 8);
        stop();
        if (hit) { setFrame(hit.mark.at); return; }
        let best = -1, bestDistance = Infinity;
        (chart.points || []).forEach((p, i) => {
          if (!p) return;
          const d = Math.hypot(p[0] - x, p[1] - y);
          if (d < bestDistance) { best = i; bestDistance = d; }
        });
        if (best >= 0) setFrame(best);
      });
    }
  }

  document.getElementById("title").textContent = data.title;
  if (!data.layers) for (const legend of document.querySelectorAll(".legend .layers")) legend.hidden = true;
  const summary = document.getElementById("summary");
  for (const line of data.summary) {
    const item = document.createElement("li");
    item.textContent = line;
    summary.appendChild(item);
  }
  slider.addEventListener("input", () => { stop(); setFrame(Number(slider.value)); });
  playButton.addEventListener("click", play);
  bindCamera();
  bindCharts();
  listPaths();
  if (data.paths.length > 0) {
    // Open at the expanded state: the start of the path morphcut chose.
    setPath(data.start_path, 0);
  }
  body.dataset.ready = "1";
})();
