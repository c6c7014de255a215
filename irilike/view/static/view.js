// The irilike live view: the session's display list as the illustration the server draws
// (an SVG at the page's view), turned by the mouse and keys.  While a drag goes on the page
// draws a wireframe itself, from the lines the server sent once per display version (float32
// points and uint32 record offsets); when it ends the server draws the new view.
//
// View matrices are as irilike's view_mat: 16 numbers, row-major, for row vectors
// (p_view = p * M); view space x, y in [-1, 1] is the largest centred square of the stage.
"use strict";
(() => {
  const token = new URLSearchParams(location.search).get("token") || "";
  const $ = (id) => document.getElementById(id);
  const stage = $("stage"), pic = $("pic"), picimg = $("picimg"), canvas = $("wire");

  // what the page knows; the tests and the benchmarks read it
  const S = window.irilikeView = {
    connected: false, ended: false, seq: 0, lost: 0, reordered: 0, messages: 0,
    version: -1, svgText: "", svgVersion: -1, pictures: 0, wires: 0, vseq: 0,
    view: null, sview: null, prsp: null, toggles: {}, flags: ["", ""], note: "", wireNote: "", error: "",
    shownVersion: -1, shownAt: 0, dragging: false, frames: 0, frameMs: [], frameAt: [], viewset: 0, wireSegments: 0,
  };
  let ws = null, retry = 500, wire = null, url = null, box = null;

  // ---------------------------------------------------------------- matrices
  const ident = () => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  function mul(a, b) {           // a then b, for row vectors
    const r = new Array(16);
    for (let i = 0; i < 4; i++) {
      for (let j = 0; j < 4; j++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[i * 4 + k] * b[k * 4 + j];
        r[i * 4 + j] = s;
      }
    }
    return r;
  }
  const trans = (x, y, z) => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1];
  const scale = (f) => [f, 0, 0, 0, 0, f, 0, 0, 0, 0, f, 0, 0, 0, 0, 1];
  function apply(m, p) {         // a point through a row-vector matrix (affine part)
    return [p[0] * m[0] + p[1] * m[4] + p[2] * m[8] + m[12],
            p[0] * m[1] + p[1] * m[5] + p[2] * m[9] + m[13],
            p[0] * m[2] + p[1] * m[6] + p[2] * m[10] + m[14]];
  }
  function rotAxis(ax, ay, az, angle) {   // rotation about a unit axis, row-vector form
    const c = Math.cos(angle), s = Math.sin(angle), t = 1 - c;
    // the column-vector matrix R, transposed
    return [t * ax * ax + c, t * ax * ay + s * az, t * ax * az - s * ay, 0,
            t * ax * ay - s * az, t * ay * ay + c, t * ay * az + s * ax, 0,
            t * ax * az + s * ay, t * ay * az - s * ax, t * az * az + c, 0,
            0, 0, 0, 1];
  }
  function det3(m) {
    return m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
           m[2] * (m[4] * m[9] - m[5] * m[8]);
  }
  const clean = (m) => m.map((v) => (Math.abs(v) < 1e-15 ? 0 : v));

  // ---------------------------------------------------------------- the stage
  function geometry() {
    const w = stage.clientWidth, h = stage.clientHeight;
    return { w, h, cx: w / 2, cy: h / 2, s: Math.min(w, h) / 2 };
  }
  function placePicture() {
    if (!box) return;
    const g = geometry();
    picimg.style.left = (g.cx + box[0] * g.s) + "px";
    picimg.style.top = (g.cy + box[1] * g.s) + "px";
    picimg.style.width = (box[2] * g.s) + "px";
    picimg.style.height = (box[3] * g.s) + "px";
  }
  function showPicture(text, ver) {
    const m = /viewBox="([-\d.e ]+)"/.exec(text.slice(0, 2000));
    box = m ? m[1].trim().split(/\s+/).map(Number) : [-1, -1, 2, 2];
    const done = () => {
      if (!S.dragging) canvas.style.display = "none";
      S.shownVersion = ver; S.shownAt = Date.now();   // (wall clock: a benchmark's latency)
    };
    if (paint(text)) {           // our own writer's SVG: drawn here, several times faster than <img>
      picimg.style.visibility = "hidden";
      pic.style.visibility = "visible";
      S.painter = "canvas";
      done();
      return;
    }
    const next = URL.createObjectURL(new Blob([text], { type: "image/svg+xml" }));
    picimg.onload = () => {      // anything else (the plotter's SVG): the browser draws it
      if (url) URL.revokeObjectURL(url);
      url = next;
      pic.style.visibility = "hidden";
      picimg.style.visibility = "visible";
      S.painter = "img";
      done();
    };
    picimg.src = next;
    placePicture();
  }

  // The SVG that irilike's writer makes (illustrate/svg.py) on a canvas: <line>, <path> (M L Z,
  // stroked or filled, dashed), <circle>, a background <rect> and a clip rectangle, inside
  // the one group that turns y up.  Anything else: false (the <img> draws it).
  const ELEMENT = /<(\/?[A-Za-z?][\w:-]*)((?:[^>"]|"[^"]*")*)>/g, ATTR = /([\w:-]+)="([^"]*)"/g;
  const NUMBER = /[MLZ]|-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?/g;
  function paint(text) {
    const g = geometry(), dpr = window.devicePixelRatio || 1;
    const W = Math.max(1, Math.round(g.w * dpr)), H = Math.max(1, Math.round(g.h * dpr));
    if (pic.width !== W || pic.height !== H) { pic.width = W; pic.height = H; }
    const ctx = pic.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, W, H);
    const k = g.s * dpr, ox = g.cx * dpr, oy = g.cy * dpr;
    let inGroup = false, inClip = false, clip = null, stroke = "", width = -1, m;
    ELEMENT.lastIndex = 0;
    ctx.lineCap = "round"; ctx.lineJoin = "round";
    while ((m = ELEMENT.exec(text)) !== null) {
      const name = m[1], a = {};
      let t;
      ATTR.lastIndex = 0;
      while ((t = ATTR.exec(m[2])) !== null) a[t[1]] = t[2];
      if (name === "?xml" || name === "title" || name === "/title" || name === "svg" || name === "/svg") continue;
      if (name === "g") {
        if (inGroup || a.transform !== "scale(1,-1)") return false;
        inGroup = true;
        ctx.setTransform(k, 0, 0, -k, ox, oy);
        if (clip) { ctx.beginPath(); ctx.rect(clip[0], clip[1], clip[2], clip[3]); ctx.clip(); }
        continue;
      }
      if (name === "/g") { inGroup = false; continue; }
      if (name === "clipPath") { inClip = true; continue; }
      if (name === "/clipPath") { inClip = false; continue; }
      if (name === "rect") {
        if (inClip) { clip = [+a.x, +a.y, +a.width, +a.height]; continue; }
        if (inGroup) return false;
        ctx.setTransform(k, 0, 0, k, ox, oy);   // the background, in the page's own y-down units
        ctx.fillStyle = a.fill || "black";
        ctx.fillRect(+a.x, +a.y, +a.width, +a.height);
        continue;
      }
      if (!inGroup) return false;
      const fill = a.fill && a.fill !== "none" ? a.fill : null;
      const st = a.stroke && a.stroke !== "none" ? a.stroke : null;
      if (st !== null) {
        if (st !== stroke) { ctx.strokeStyle = st; stroke = st; }
        const w = +(a["stroke-width"] || 1);
        if (w !== width) { ctx.lineWidth = w; width = w; }
      }
      const dash = a["stroke-dasharray"];
      if (dash) {
        ctx.setLineDash(dash.split(/[\s,]+/).map(Number));
        ctx.lineDashOffset = +(a["stroke-dashoffset"] || 0);
      }
      ctx.beginPath();
      if (name === "line") {
        ctx.moveTo(+a.x1, +a.y1);
        ctx.lineTo(+a.x2, +a.y2);
      } else if (name === "path") {
        const d = (a.d || "").match(NUMBER) || [];
        for (let i = 0; i < d.length;) {
          const op = d[i++];
          if (op === "M") ctx.moveTo(+d[i++], +d[i++]);
          else if (op === "L") ctx.lineTo(+d[i++], +d[i++]);
          else if (op === "Z") ctx.closePath();
          else return false;
        }
      } else if (name === "circle") {
        ctx.arc(+a.cx, +a.cy, +a.r, 0, 2 * Math.PI);
      } else {
        return false;
      }
      if (fill) { ctx.fillStyle = fill; ctx.fill(); }
      if (st !== null) ctx.stroke();
      if (dash) ctx.setLineDash([]);
    }
    return true;
  }

  // ---------------------------------------------------------------- the wireframe
  let img = null, px = null, py = null, pz = null;
  // The wireframe's pixels per CSS pixel: the screen's, halved for the rest of a drag whose
  // frames come slower than about 40 a second (a big wireframe on a slow or busy machine).
  let wireScale = 0;
  function drawWire(m) {
    const t0 = performance.now();
    const g = geometry(), dpr = wireScale || window.devicePixelRatio || 1;
    const W = Math.max(1, Math.round(g.w * dpr)), H = Math.max(1, Math.round(g.h * dpr));
    if (canvas.width !== W || canvas.height !== H || !img) {
      canvas.width = W; canvas.height = H;
      img = canvas.getContext("2d").createImageData(W, H);
    }
    const buf = new Uint32Array(img.data.buffer);
    buf.fill(0xffffffff);
    if (wire) {
      const full = S.prsp ? mul(m, S.prsp) : m;
      const n = wire.points.length / 3, P = wire.points;
      if (!px || px.length < n) { px = new Float32Array(n); py = new Float32Array(n); pz = new Float32Array(n); }
      const s = g.s * dpr, cx = g.cx * dpr, cy = g.cy * dpr;
      const persp = full[3] !== 0 || full[7] !== 0 || full[11] !== 0 || full[15] !== 1;
      let zmin = Infinity, zmax = -Infinity;
      for (let i = 0, j = 0; i < n; i++, j += 3) {
        const x = P[j], y = P[j + 1], z = P[j + 2];
        let X = x * full[0] + y * full[4] + z * full[8] + full[12];
        let Y = x * full[1] + y * full[5] + z * full[9] + full[13];
        let Z = x * full[2] + y * full[6] + z * full[10] + full[14];
        if (persp) {
          let w = x * full[3] + y * full[7] + z * full[11] + full[15];
          if (Math.abs(w) < 1e-12) w = 1e-12;
          X /= w; Y /= w; Z /= w;
        }
        px[i] = cx + X * s; py[i] = cy - Y * s; pz[i] = Z;
        if (Z < zmin) zmin = Z;
        if (Z > zmax) zmax = Z;
      }
      const zr = zmax > zmin ? 1 / (zmax - zmin) : 0, off = wire.offsets;
      for (let r = 0; r < wire.records; r++) {
        for (let i = off[r], e = off[r + 1] - 1; i < e; i++) {
          // nearer is darker: greys from 0 (nearest) to 150
          const grey = Math.round(150 * (1 - ((pz[i] + pz[i + 1]) * 0.5 - zmin) * zr));
          line(buf, W, H, px[i], py[i], px[i + 1], py[i + 1], 0xff000000 | (grey << 16) | (grey << 8) | grey);
        }
      }
    }
    canvas.getContext("2d").putImageData(img, 0, 0);
    const now = performance.now();
    if (S.dragging && now - t0 > 25 && !wireScale) wireScale = (window.devicePixelRatio || 1) / 2;
    S.frames++;
    S.frameMs.push(now - t0);
    S.frameAt.push(now);
    if (S.frameMs.length > 2000) { S.frameMs.splice(0, 1000); S.frameAt.splice(0, 1000); }
  }
  function line(buf, W, H, x0, y0, x1, y1, c) {   // one pixel wide, clipped to the canvas
    const xm = W - 1, ym = H - 1;
    if (x0 < 0 || x0 > xm || y0 < 0 || y0 > ym || x1 < 0 || x1 > xm || y1 < 0 || y1 > ym) {
      // Liang-Barsky, on scalars (no arrays: this runs for every segment of every frame)
      const dx = x1 - x0, dy = y1 - y0;
      let t0 = 0, t1 = 1, r;
      if (dx === 0) { if (x0 < 0 || x0 > xm) return; } else {
        const a = -x0 / dx, b = (xm - x0) / dx;
        if (dx > 0) { if (a > t0) t0 = a; if (b < t1) t1 = b; } else { if (b > t0) t0 = b; if (a < t1) t1 = a; }
      }
      if (dy === 0) { if (y0 < 0 || y0 > ym) return; } else {
        const a = -y0 / dy, b = (ym - y0) / dy;
        if (dy > 0) { if (a > t0) t0 = a; if (b < t1) t1 = b; } else { if (b > t0) t0 = b; if (a < t1) t1 = a; }
      }
      if (t0 > t1) return;
      r = x0; x0 = r + t0 * dx; x1 = r + t1 * dx;
      r = y0; y0 = r + t0 * dy; y1 = r + t1 * dy;
    }
    const adx = x1 > x0 ? x1 - x0 : x0 - x1, ady = y1 > y0 ? y1 - y0 : y0 - y1;
    const steps = (adx > ady ? adx : ady) | 0;
    if (steps === 0) { buf[(y0 | 0) * W + (x0 | 0)] = c; return; }
    const sx = (x1 - x0) / steps, sy = (y1 - y0) / steps;
    let x = x0 + 0.5, y = y0 + 0.5;
    for (let i = 0; i <= steps; i++, x += sx, y += sy) buf[(y | 0) * W + (x | 0)] = c;
  }
  let frameWanted = false;
  function frame() {
    if (frameWanted) return;
    frameWanted = true;
    requestAnimationFrame(() => { frameWanted = false; drawWire(S.view); });
  }
  function showWire() {
    canvas.style.display = "block";
    pic.style.visibility = "hidden";
    picimg.style.visibility = "hidden";
  }

  // ---------------------------------------------------------------- views
  function centre() {            // the middle of the lines' box, in world space
    if (!wire) return [0, 0, 0];
    return wire.centre;
  }
  function setView(m, send) {
    S.view = clean(m);
    S.vseq++;
    if (send) sendView();
  }
  function sendView(follow) {
    send({ t: "view", m: follow ? null : S.view, vseq: S.vseq });
  }
  function standard(rot) {       // a standard view keeping the size and where the middle is
    const v = S.view || ident(), c = centre();
    const f = Math.cbrt(Math.abs(det3(v))) || 1;
    const r = mul(rot, scale(f));
    const now = apply(v, c), there = apply(r, c);
    setView(mul(r, trans(now[0] - there[0], now[1] - there[1], now[2] - there[2])), true);
    showWire();
    drawWire(S.view);
  }
  const VIEWS = {
    front: [1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1],
    side: [0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1],
    top: ident(),
    iso: [-0.707107, -0.408248, 0.577350, 0, 0.707107, -0.408248, 0.577350, 0,
          0, 0.816496, 0.577350, 0, 0, 0, 0, 1],
  };
  function reset() {
    if (S.sview) S.view = S.sview.slice();
    S.vseq++;
    sendView(true);
    showWire();
    drawWire(S.view);
  }
  function about(m, rot) {       // turn the current view about the lines' middle
    const c = apply(m, centre());
    return mul(mul(mul(m, trans(-c[0], -c[1], -c[2])), rot), trans(c[0], c[1], c[2]));
  }
  function sphere(x, y) {        // Shoemake's arcball: a stage point on the unit sphere
    const g = geometry();
    let a = (x - g.cx) / g.s, b = (g.cy - y) / g.s;
    const d = a * a + b * b;
    if (d > 1) { const k = 1 / Math.sqrt(d); a *= k; b *= k; return [a, b, 0]; }
    return [a, b, Math.sqrt(1 - d)];
  }

  // ---------------------------------------------------------------- mouse and keys
  let drag = null, wheelTimer = 0;
  stage.addEventListener("contextmenu", (e) => e.preventDefault());
  stage.addEventListener("pointerdown", (e) => {
    if (!S.view) return;
    stage.focus();
    try { stage.setPointerCapture(e.pointerId); } catch (err) { /* a pointer the browser does not track */ }
    drag = { x: e.clientX, y: e.clientY, start: S.view.slice(), mode: (e.button === 2 || e.shiftKey) ? "pan" : "turn",
             rect: stage.getBoundingClientRect() };
    S.dragging = true;
    wireScale = 0;
    stage.classList.add("dragging");
    showWire();
    drawWire(S.view);
  });
  stage.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const g = geometry(), r = drag.rect;
    if (drag.mode === "pan") {
      const dx = (e.clientX - drag.x) / g.s, dy = -(e.clientY - drag.y) / g.s;
      S.view = clean(mul(drag.start, trans(dx, dy, 0)));
    } else {
      const a = sphere(drag.x - r.left, drag.y - r.top), b = sphere(e.clientX - r.left, e.clientY - r.top);
      let ax = a[1] * b[2] - a[2] * b[1], ay = a[2] * b[0] - a[0] * b[2], az = a[0] * b[1] - a[1] * b[0];
      const len = Math.hypot(ax, ay, az);
      if (len < 1e-9) return;
      ax /= len; ay /= len; az /= len;
      const angle = 2 * Math.atan2(len, a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
      S.view = clean(about(drag.start, rotAxis(ax, ay, az, angle)));
    }
    frame();
  });
  function endDrag() {
    if (!drag) return;
    drag = null;
    S.dragging = false;
    stage.classList.remove("dragging");
    setView(S.view, true);
  }
  stage.addEventListener("pointerup", endDrag);
  stage.addEventListener("pointercancel", endDrag);
  stage.addEventListener("wheel", (e) => {
    if (!S.view) return;
    e.preventDefault();
    S.view = clean(mul(S.view, scale(Math.exp(-Math.max(-200, Math.min(200, e.deltaY)) * 0.002))));
    S.vseq++;                    // a picture of an older view that comes meanwhile is not shown
    showWire();
    frame();
    clearTimeout(wheelTimer);
    wheelTimer = setTimeout(() => sendView(), 200);
  }, { passive: false });
  function turnBy(ax, ay, az, degrees) {
    setView(about(S.view, rotAxis(ax, ay, az, degrees * Math.PI / 180)), true);
    showWire();
    drawWire(S.view);
  }
  function panBy(dx, dy) {
    setView(mul(S.view, trans(dx, dy, 0)), true);
    showWire();
    drawWire(S.view);
  }
  stage.addEventListener("keydown", (e) => {
    if (!S.view) return;
    const k = e.key, step = 5;
    const keys = {
      ArrowLeft: () => (e.shiftKey ? panBy(-0.05, 0) : turnBy(0, 1, 0, -step)),
      ArrowRight: () => (e.shiftKey ? panBy(0.05, 0) : turnBy(0, 1, 0, step)),
      ArrowUp: () => (e.shiftKey ? panBy(0, 0.05) : turnBy(1, 0, 0, -step)),
      ArrowDown: () => (e.shiftKey ? panBy(0, -0.05) : turnBy(1, 0, 0, step)),
      PageUp: () => turnBy(0, 0, 1, step), PageDown: () => turnBy(0, 0, 1, -step),
      "+": () => zoomBy(1.1), "=": () => zoomBy(1.1), "-": () => zoomBy(1 / 1.1),
      r: reset, Home: reset, f: () => standard(VIEWS.front), s: () => standard(VIEWS.side),
      t: () => standard(VIEWS.top), i: () => standard(VIEWS.iso), v: setViewMat,
    };
    if (keys[k] && !e.ctrlKey && !e.metaKey && !e.altKey) { e.preventDefault(); keys[k](); }
  });
  function zoomBy(f) {
    setView(mul(S.view, scale(f)), true);
    showWire();
    drawWire(S.view);
  }
  function setViewMat() { if (S.view) send({ t: "setviewmat", m: S.view }); }
  function exportAs(fmt) {
    if (!S.view) return;
    const a = document.createElement("a");
    a.href = `export.${fmt}?token=${encodeURIComponent(token)}&m=${S.view.join(",")}`;
    a.download = `irilike-view.${fmt}`;
    document.body.appendChild(a);
    a.click();
    a.remove();
  }
  $("v-front").onclick = () => standard(VIEWS.front);
  $("v-side").onclick = () => standard(VIEWS.side);
  $("v-top").onclick = () => standard(VIEWS.top);
  $("v-iso").onclick = () => standard(VIEWS.iso);
  $("v-reset").onclick = reset;
  $("setview").onclick = setViewMat;
  for (const fmt of ["svg", "eps", "pdf"]) $("x-" + fmt).onclick = () => exportAs(fmt);
  for (const name of ["depthcue", "hiddenlines"]) {
    $("o-" + name).onchange = (e) => send({ t: "option", name, value: e.target.value });
  }
  for (const name of ["halo", "silhouettes"]) {
    $("o-" + name).onchange = (e) => send({ t: "option", name, value: e.target.checked ? "on" : "off" });
  }
  window.addEventListener("resize", () => {
    if (S.svgText && S.painter === "canvas") paint(S.svgText); else placePicture();
    if (canvas.style.display === "block") drawWire(S.view);
  });

  // ---------------------------------------------------------------- the socket
  function send(msg) { if (ws && ws.readyState === 1) ws.send(JSON.stringify(msg)); }
  function status() {
    $("conn").textContent = S.ended ? "the irilike session has ended" : (S.connected ? "connected" : "reconnecting");
    $("conn").className = S.connected ? "" : "off";
    const ms = S.lastMs !== undefined ? ` · drawn in ${S.lastMs} ms` : "";
    $("info").textContent = S.version >= 0 ? `display ${S.version}` + ms +
      ` · illustrt ${S.flags[0] || "(none)"} · irit2ps ${S.flags[1] || "(none)"}` : "";
    $("note").textContent = [S.note, S.wireNote].filter(Boolean).join(" · ");
    $("err").textContent = S.error;
  }
  function connect() {
    ws = new WebSocket(`ws://${location.host}/ws?token=${encodeURIComponent(token)}`);
    ws.binaryType = "arraybuffer";
    ws.onopen = () => {
      S.connected = true; S.seq = 0; retry = 500;
      if (S.view) sendView(S.following);   // a page coming back keeps its view and its count
      status();
    };
    ws.onclose = (e) => {
      S.connected = false;
      if (e.code === 1001) S.ended = true;
      status();
      if (!S.ended) setTimeout(connect, retry);
      retry = Math.min(retry * 2, 5000);
    };
    ws.onmessage = (e) => receive(e.data);
  }
  function receive(data) {
    const dv = new DataView(data), n = dv.getUint32(0, true);
    const h = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 4, n)));
    const body = 4 + n;
    S.messages++;
    if (h.seq === S.seq + 1) S.seq = h.seq;
    else if (h.seq > S.seq + 1) { S.lost += h.seq - S.seq - 1; S.seq = h.seq; } else S.reordered++;
    if (h.t === "state") {
      S.version = h.ver; S.flags = h.flags; S.toggles = h.toggles; S.prsp = h.prsp; S.sview = h.sview;
      if (!S.view) S.view = h.sview.slice();
      $("o-depthcue").value = h.toggles.depthcue; $("o-hiddenlines").value = h.toggles.hiddenlines;
      $("o-halo").checked = h.toggles.halo === "on"; $("o-silhouettes").checked = h.toggles.silhouettes === "on";
      $("empty").style.display = h.items ? "none" : "block";
    } else if (h.t === "svg") {
      if (h.vseq !== S.vseq || S.dragging) return;   // a newer view is on its way
      S.view = h.m;
      S.following = arraysEqual(h.m, S.sview);
      S.svgText = new TextDecoder().decode(new Uint8Array(data, body));
      S.svgVersion = h.ver; S.svgAt = Date.now(); S.pictures++; S.lastMs = h.ms; S.note = h.note; S.error = "";
      showPicture(S.svgText, h.ver);
    } else if (h.t === "wire") {
      const pts = new Float32Array(data.slice(body, body + 12 * h.points));
      const off = new Uint32Array(data.slice(body + 12 * h.points, body + 12 * h.points + 4 * (h.records + 1)));
      let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      for (let i = 0; i < pts.length; i += 3) {
        for (let k = 0; k < 3; k++) { const v = pts[i + k]; if (v < lo[k]) lo[k] = v; if (v > hi[k]) hi[k] = v; }
      }
      const centre = pts.length ? [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2) : [0, 0, 0];
      wire = { points: pts, offsets: off, records: h.records, centre };
      S.wires++; S.wireSegments = h.sent; S.wireVersion = h.ver;
      S.wireNote = h.sent < h.segments
        ? `the drag wireframe shows ${h.sent.toLocaleString()} of ${h.segments.toLocaleString()} segments` : "";
    } else if (h.t === "viewset") {
      S.viewset++;
      S.note = "view_mat is now this view";
    } else if (h.t === "error") {
      S.error = h.msg;
    }
    status();
  }
  function arraysEqual(a, b) {
    return !!a && !!b && a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) < 1e-9);
  }
  S.following = true;
  S.drop = () => { if (ws) ws.close(); };   // (tests: the socket lost, the page reconnects by itself)
  connect();
  status();
})();
