// The animation player of the manip report: for every div of class player,
// reads its run from the JSON script inside it and draws the arms, obstacles,
// goals and tip path with play/pause, a time slider and a speed choice.
// Planar runs get one view; spatial runs three orthographic views.
(function () {
  "use strict";
  // Errors of the page, for the self-check (#selftest).
  var errors = [];
  window.addEventListener("error", function (e) { errors.push(String(e.message)); });
  var SVG = "http://www.w3.org/2000/svg";
  var ARM_COLORS = ["#333333", "#1f5fa8"];
  function el(name, attrs, parent) {
    var e = document.createElementNS(SVG, name);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function niceLength(span) {
    var target = span / 5, p = Math.pow(10, Math.floor(Math.log10(target)));
    var best = p;
    [1, 2, 5, 10].forEach(function (m) { if (m * p <= target) best = m * p; });
    return best;
  }
  function fmt(x, unit) {
    if (x === null || !isFinite(x)) return "—";
    return (Math.abs(x) >= 0.01 || x === 0 ? x.toFixed(4) : x.toExponential(2)) + " " + unit;
  }
  // One orthographic view: world axes `a`, `b` drawn right and up.
  function View(parent, data, a, b, label, size) {
    var pad = 28, w = size, h = size;
    var svg = el("svg", { width: w, height: h + 18, viewBox: "0 0 " + w + " " + (h + 18),
      "font-family": "sans-serif", "font-size": "11", "class": "view" }, parent);
    el("rect", { width: w, height: h + 18, fill: "#ffffff", stroke: "#ccc" }, svg);
    var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    function grow(u, v, r) {
      if (u === null || v === null) return;
      lo[0] = Math.min(lo[0], u - r); hi[0] = Math.max(hi[0], u + r);
      lo[1] = Math.min(lo[1], v - r); hi[1] = Math.max(hi[1], v + r);
    }
    var d = data.dim;
    data.arms.forEach(function (arm) {
      for (var i = 0; i < arm.segments.length; i += d) grow(arm.segments[i + a], arm.segments[i + b], arm.radius);
    });
    data.obstacles.concat(data.goals).forEach(function (p) {
      for (var i = 0; i < p.positions.length; i += d) grow(p.positions[i + a], p.positions[i + b], p.radius);
      var edges = p.outline || [];
      for (var j = 0; j < edges.length; j += 3) grow(edges[j + a], edges[j + b], (p.width || 0) / 2);
    });
    grow(0, 0, 0);
    var span = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-3) * 1.08;
    var cu = (lo[0] + hi[0]) / 2, cv = (lo[1] + hi[1]) / 2;
    var scale = (size - 2 * pad) / span;
    this.map = function (u, v) { return [w / 2 + (u - cu) * scale, h / 2 - (v - cv) * scale]; };
    this.scale = scale;
    var names = ["x", "y", "z"];
    el("text", { x: 6, y: 14, "font-size": "12" }, svg).textContent = label;
    // World axes at the origin and a scale bar.
    var bar = niceLength(span), o = this.map(0, 0);
    var ax = this.map(bar, 0), ay = this.map(0, bar);
    el("line", { x1: o[0], y1: o[1], x2: ax[0], y2: ax[1], stroke: "#d62728", "stroke-width": 1.5 }, svg);
    el("line", { x1: o[0], y1: o[1], x2: ay[0], y2: ay[1], stroke: "#2ca02c", "stroke-width": 1.5 }, svg);
    el("text", { x: ax[0] + 3, y: ax[1] + 4, fill: "#d62728" }, svg).textContent = names[a];
    el("text", { x: ay[0] + 3, y: ay[1] - 2, fill: "#2ca02c" }, svg).textContent = names[b];
    el("rect", { x: o[0] - 5, y: o[1] - 5, width: 10, height: 10, fill: "none", stroke: "#000", "stroke-width": 1.5 }, svg);
    var by = h + 8;
    el("line", { x1: 10, y1: by, x2: 10 + bar * scale, y2: by, stroke: "#000", "stroke-width": 2 }, svg);
    el("text", { x: 16 + bar * scale, y: by + 4 }, svg).textContent = (bar >= 1 ? bar + " m" : Math.round(bar * 1000) / 10 + " cm");
    // Moving parts.
    this.path = data.arms.map(function () {
      return el("polyline", { fill: "none", stroke: "#1f77b4", "stroke-width": 1, points: "" }, svg);
    });
    this.start = data.arms.map(function () {
      return el("circle", { r: 3, fill: "#1f77b4" }, svg);
    });
    // Each arm's base: a filled triangle at its first joint.
    var map0 = this.map;
    data.arms.forEach(function (arm) {
      var s = arm.segments;
      if (s[a] === null) return;
      var p = map0(s[a], s[b]);
      el("polygon", { points: (p[0] - 7) + "," + (p[1] + 8) + " " + (p[0] + 7) + "," + (p[1] + 8) + " " + p[0] + "," + (p[1] - 2),
        fill: "#555" }, svg);
    });
    var map1 = this.map;
    this.obstacles = data.obstacles.map(function (p) {
      if (!p.outline) {
        return el("circle", { r: Math.max(3, p.radius * scale), fill: "#d62728", "fill-opacity": 0.35, stroke: "#d62728" }, svg);
      }
      // A solid: its edges at the first frame, moved with its point.
      var g = el("g", {}, svg), e = p.outline;
      var wide = p.width > 0;
      for (var i = 0; i < e.length; i += 6) {
        var p0 = map1(e[i + a], e[i + b]), p1 = map1(e[i + 3 + a], e[i + 3 + b]);
        el("line", { x1: p0[0], y1: p0[1], x2: p1[0], y2: p1[1], stroke: "#d62728",
          "stroke-opacity": wide ? 0.35 : 0.8, "stroke-width": wide ? Math.max(3, p.width * scale) : 1.5,
          "stroke-linecap": wide ? "round" : "butt" }, g);
      }
      g.origin = map1(p.positions[a], p.positions[b]);
      return g;
    });
    this.goals = data.goals.map(function () {
      return el("circle", { r: 5, fill: "none", stroke: "#2ca02c", "stroke-width": 2 }, svg);
    });
    this.links = data.arms.map(function (arm, k) {
      var lines = [];
      for (var i = 0; i < arm.links; i++) {
        lines.push(el("line", { stroke: ARM_COLORS[k % 2], "stroke-width": Math.max(3, 2 * arm.radius * scale),
          "stroke-linecap": "round", "stroke-opacity": arm.radius > 0 ? 0.75 : 1 }, svg));
      }
      return lines;
    });
    this.joints = data.arms.map(function (arm) {
      var dots = [];
      for (var i = 0; i <= arm.links; i++) dots.push(el("circle", { r: 2.5, fill: "#ffffff", stroke: "#000" }, svg));
      return dots;
    });
    this.a = a; this.b = b; this.data = data; this.svg = svg;
  }
  View.prototype.draw = function (f) {
    var d = this.data.dim, a = this.a, b = this.b, map = this.map;
    var self = this;
    this.data.arms.forEach(function (arm, k) {
      var base = f * arm.links * 2 * d, tipPoints = [];
      for (var i = 0; i < arm.links; i++) {
        var s = arm.segments, p = base + i * 2 * d;
        var p0 = map(s[p + a], s[p + b]), p1 = map(s[p + d + a], s[p + d + b]);
        var line = self.links[k][i];
        line.setAttribute("x1", p0[0]); line.setAttribute("y1", p0[1]);
        line.setAttribute("x2", p1[0]); line.setAttribute("y2", p1[1]);
        self.joints[k][i].setAttribute("cx", p0[0]); self.joints[k][i].setAttribute("cy", p0[1]);
        if (i + 1 === arm.links) { self.joints[k][i + 1].setAttribute("cx", p1[0]); self.joints[k][i + 1].setAttribute("cy", p1[1]); }
      }
      // Tip path so far (the end of the last link).
      for (var g = 0; g <= f; g++) {
        var q = g * arm.links * 2 * d + (arm.links - 1) * 2 * d + d;
        if (arm.segments[q + a] !== null) {
          var m = map(arm.segments[q + a], arm.segments[q + b]);
          tipPoints.push(m[0].toFixed(1) + "," + m[1].toFixed(1));
        }
      }
      self.path[k].setAttribute("points", tipPoints.join(" "));
      if (tipPoints.length) {
        var first = tipPoints[0].split(",");
        self.start[k].setAttribute("cx", first[0]); self.start[k].setAttribute("cy", first[1]);
      }
    });
    [[this.data.obstacles, this.obstacles], [this.data.goals, this.goals]].forEach(function (pair) {
      pair[0].forEach(function (p, i) {
        var m = map(p.positions[f * d + a], p.positions[f * d + b]), shape = pair[1][i];
        if (shape.origin) {
          shape.setAttribute("transform", "translate(" + (m[0] - shape.origin[0]) + "," + (m[1] - shape.origin[1]) + ")");
        } else {
          shape.setAttribute("cx", m[0]); shape.setAttribute("cy", m[1]);
        }
      });
    });
  };
  function Player(root) {
    var data = JSON.parse(root.querySelector("script[type='application/json']").textContent);
    var controls = document.createElement("div");
    controls.className = "controls";
    root.appendChild(controls);
    var button = document.createElement("button");
    button.textContent = "Play";
    controls.appendChild(button);
    var slider = document.createElement("input");
    slider.type = "range"; slider.min = 0; slider.max = data.t.length - 1; slider.value = 0;
    slider.style.width = "360px";
    controls.appendChild(slider);
    var speed = document.createElement("select");
    [0.25, 0.5, 1, 2, 4, 8].forEach(function (s) {
      var o = document.createElement("option"); o.value = s; o.textContent = s + "×"; if (s === 1) o.selected = true; speed.appendChild(o);
    });
    controls.appendChild(speed);
    var readout = document.createElement("span");
    readout.className = "readout";
    controls.appendChild(readout);
    if (data.arms.length > 1) {
      var key = document.createElement("span");
      key.className = "readout";
      data.labels.forEach(function (label, k) {
        var swatch = document.createElement("span");
        swatch.textContent = "  ■ " + label;
        swatch.style.color = ARM_COLORS[k % 2];
        key.appendChild(swatch);
      });
      controls.appendChild(key);
    }
    var views = document.createElement("div");
    root.appendChild(views);
    var list = data.dim === 2
      ? [new View(views, data, 0, 1, "the plane (x, y)", 440)]
      : [new View(views, data, 0, 1, "top (x, y)", 300), new View(views, data, 0, 2, "front (x, z)", 300),
         new View(views, data, 1, 2, "side (y, z)", 300)];
    var frame = 0, time = 0, playing = false, last = null;
    function show(f) {
      frame = f;
      slider.value = f;
      list.forEach(function (v) { v.draw(f); });
      readout.textContent = "  t = " + data.t[f].toFixed(2) + " s   " + (data.tracking_error.length
        ? "tracking error " + fmt(data.tracking_error[f], "rad")
        : "goal distance " + fmt(data.goal_distance[f], "m") + "   clearance " + fmt(data.clearance[f], "m"));
    }
    function tick(now) {
      if (!playing) return;
      if (last !== null) time += (now - last) / 1000 * parseFloat(speed.value);
      last = now;
      var f = frame;
      while (f + 1 < data.t.length && data.t[f + 1] <= time) f++;
      show(f);
      if (f + 1 >= data.t.length) { pause(); return; }
      requestAnimationFrame(tick);
    }
    function play() {
      if (frame + 1 >= data.t.length) { frame = 0; time = data.t[0]; }
      playing = true; last = null; button.textContent = "Pause";
      requestAnimationFrame(tick);
    }
    function pause() { playing = false; button.textContent = "Play"; }
    button.addEventListener("click", function () { if (playing) pause(); else play(); });
    slider.addEventListener("input", function () { pause(); var f = parseInt(slider.value, 10); time = data.t[f]; show(f); });
    show(0);
    this.name = root.getAttribute("data-name");
    this.frames = data.t.length;
    this.frame = function () { return frame; };
    this.play = play;
    this.pause = pause;
    this.show = show;
  }
  window.manipPlayers = [];
  document.querySelectorAll("div.player").forEach(function (root) {
    try {
      window.manipPlayers.push(new Player(root));
    } catch (e) {
      errors.push(root.getAttribute("data-name") + ": " + e);
    }
  });
  // #only=NAME shows that scenario alone (for a screenshot of it).
  var only = /^#only=([A-Za-z0-9_-]+)/.exec(location.hash);
  if (only) {
    document.getElementById("summary").style.display = "none";
    document.querySelectorAll("section.scenario").forEach(function (s) {
      s.style.display = s.id === only[1] ? "" : "none";
    });
  }
  // #selftest plays every player and checks every figure, then writes what
  // it found as JSON into a pre element of id selftest.
  if (location.hash === "#selftest") {
    window.manipPlayers.forEach(function (p) { p.play(); });
    setTimeout(function () {
      var report = { errors: errors, players: [], figures: [] };
      window.manipPlayers.forEach(function (p) {
        report.players.push({ name: p.name, frames: p.frames, frame: p.frame() });
      });
      document.querySelectorAll("figure > svg").forEach(function (svg, i) {
        // Text drawn (transforms applied) beyond the figure's own box.
        var box = svg.getBoundingClientRect(), outside = [];
        var bb = svg.getBBox();
        svg.querySelectorAll("text").forEach(function (t) {
          var b = t.getBoundingClientRect();
          if (b.left < box.left - 0.5 || b.top < box.top - 0.5 || b.right > box.right + 0.5 ||
              b.bottom > box.bottom + 0.5) outside.push(t.textContent);
        });
        var section = svg.closest("section");
        report.figures.push({ scenario: section ? section.id : "", index: i,
          width: bb.width, height: bb.height, outside: outside });
      });
      var pre = document.createElement("pre");
      pre.id = "selftest";
      pre.textContent = JSON.stringify(report);
      document.body.appendChild(pre);
    }, 1500);
  }
})();
