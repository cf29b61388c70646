// The lot's drawing, shared by the run report (report.html) and the live page
// (live.html, `autopark serve --http`): one renderer, so the live lot looks as the
// report of the same run does. Inlined into both pages by the CLI (no external script).
//
// lotView(canvas, lot) takes the lot's geometry as `report::lot_json` gives it (bounds,
// drivable, obstacles, spaces with their corners, vehicle), sizes the canvas to the
// lot's aspect (at most as tall as it is wide), and returns the world-to-canvas
// mapping and the drawing steps.
"use strict";
function lotView(cv, lot) {
  const ctx = cv.getContext("2d");
  const [x0, y0, x1, y1] = lot.bounds;
  const pad = 20;
  // A tall lot (a TPCAP case's slot and its aisle) may make the canvas taller than
  // the page gave it, up to as tall as it is wide: fitted to the given height, it was a
  // strip a quarter of the canvas wide, too small to see a squeeze in.
  const tallest = Math.max(cv.height, cv.width);
  const scale = Math.min((cv.width - 2 * pad) / (x1 - x0), (tallest - 2 * pad) / (y1 - y0));
  cv.height = Math.ceil((y1 - y0) * scale + 2 * pad);
  const X = (x) => pad + (x - x0) * scale;
  const Y = (y) => cv.height - pad - (y - y0) * scale;
  const v = lot.vehicle;
  function poly(pts, fill, stroke, width) {
    ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(X(p[0]), Y(p[1])) : ctx.moveTo(X(p[0]), Y(p[1]))));
    ctx.closePath();
    if (fill) { ctx.fillStyle = fill; ctx.fill(); }
    if (stroke) { ctx.strokeStyle = stroke; ctx.lineWidth = width || 1; ctx.stroke(); }
  }
  function line(pts, stroke, width, dash) {
    ctx.beginPath();
    pts.forEach((p, i) => (i ? ctx.lineTo(X(p[0]), Y(p[1])) : ctx.moveTo(X(p[0]), Y(p[1]))));
    ctx.setLineDash(dash || []);
    ctx.strokeStyle = stroke; ctx.lineWidth = width || 1; ctx.stroke();
    ctx.setLineDash([]);
  }
  // The car's outline at rear-axle pose (x, y, th).
  function footprint(x, y, th) {
    const c = Math.cos(th), s = Math.sin(th), f = v.wheelbase + v.front_overhang, b = v.rear_overhang, w = v.width / 2;
    return [[-b, -w], [f, -w], [f, w], [-b, w]].map(([u, q]) => [x + u * c - q * s, y + u * s + q * c]);
  }
  // The lot: ground, drivable area, obstacles, and each space as `stateOf(space)` says:
  // "occupied" (red, a parked car drawn in it), "unknown" (amber, no fresh report: held
  // as taken) or "free".
  function drawLot(stateOf) {
    ctx.clearRect(0, 0, cv.width, cv.height);
    ctx.fillStyle = "#f4f4f0"; ctx.fillRect(0, 0, cv.width, cv.height);
    poly(lot.drivable, "#fff", "#333", 2);
    for (const o of lot.obstacles) poly(o.polygon, o.kind === "kerb" ? "#b8a890" : "#999", "#666", 1);
    for (const sp of lot.spaces) {
      const state = stateOf(sp);
      const fill = state === "occupied" ? "rgba(200,50,50,0.35)" : state === "unknown" ? "rgba(230,160,0,0.35)" : null;
      poly(sp.corners, fill, "#5a5ac8", 1);
      const cx = sp.corners.reduce((a, p) => a + p[0], 0) / 4, cy = sp.corners.reduce((a, p) => a + p[1], 0) / 4;
      ctx.fillStyle = "#2a2a80"; ctx.font = "12px sans-serif";
      ctx.fillText(state === "unknown" ? sp.id + "?" : sp.id, X(cx) - 8, Y(cy) + 4);
      if (state === "occupied") {
        // A parked car along the space's axis (corner 0 to corner 1).
        const th = Math.atan2(sp.corners[1][1] - sp.corners[0][1], sp.corners[1][0] - sp.corners[0][0]);
        const off = (v.wheelbase + v.front_overhang - v.rear_overhang) / 2;
        poly(footprint(cx - off * Math.cos(th), cy - off * Math.sin(th), th), "rgba(90,90,90,0.6)", null);
      }
    }
  }
  // Plans in order; those before `cur` were replaced (greyed, dashed), the current one
  // blue forward and orange in reverse.
  function drawPlans(plans, cur) {
    plans.forEach((p, i) => {
      for (const seg of p.segments) {
        const pts = seg.poses.map((q) => [q[0], q[1]]);
        if (i < cur) line(pts, "#bbb", 2, [6, 4]);
        else line(pts, seg.gear === "forward" ? "#1f6fd1" : "#e07b00", 2);
      }
    });
  }
  // The driven trail (green) and the car at `pose` ({x, y, theta}).
  function drawCar(trail, pose) {
    line(trail, "#2a2", 2);
    poly(footprint(pose.x, pose.y, pose.theta), "rgba(30,160,60,0.55)", "#063", 2);
  }
  return { ctx, X, Y, scale, pad, poly, line, footprint, drawLot, drawPlans, drawCar };
}
