// Independent FOLD check for the tests, with the npm `fold` library.
// Usage: node check_fold.js FILE.fold   (NODE_PATH must reach the `fold` package)
// Prints {"ok": bool, "frames": n, "problems": [...]}; exits 1 when a rule is broken.
const FOLD = require('fold');
const fs = require('fs');

const file = JSON.parse(fs.readFileSync(process.argv[2], 'utf8'));
const problems = [];
const fail = (frame, message) => problems.push(`frame ${frame}: ${message}`);

if (file.file_spec !== 1.2) problems.push(`file_spec is ${file.file_spec}, not 1.2`);
const top = Object.assign({}, file);
delete top.file_frames;
const frames = [top].concat(file.file_frames || []);

frames.forEach((frame, index) => {
  for (const key of ['vertices_coords', 'edges_vertices', 'edges_assignment', 'edges_foldAngle', 'faces_vertices']) {
    if (!Array.isArray(frame[key])) fail(index, `missing ${key}`);
  }
  if (frame.frame_unit !== 'mm') fail(index, `frame_unit is ${frame.frame_unit}`);
  const nv = frame.vertices_coords.length;
  const ne = frame.edges_vertices.length;
  if (frame.edges_assignment.length !== ne || frame.edges_foldAngle.length !== ne) fail(index, 'edge arrays differ in length');
  frame.edges_vertices.forEach(([a, b], e) => {
    if (!(a >= 0 && a < nv && b >= 0 && b < nv && a !== b)) fail(index, `edge ${e} has bad vertices`);
  });
  frame.faces_vertices.forEach((face, f) => face.forEach((v) => { if (!(v >= 0 && v < nv)) fail(index, `face ${f} has bad vertex ${v}`); }));
  // Assignment and fold angle agree, as the spec defines them.
  frame.edges_assignment.forEach((a, e) => {
    const angle = frame.edges_foldAngle[e];
    if (!'MVBFUCJ'.includes(a) || a.length !== 1) fail(index, `edge ${e} has assignment ${a}`);
    if (a === 'V' && !(angle > 0)) fail(index, `valley edge ${e} has fold angle ${angle}`);
    if (a === 'M' && !(angle < 0)) fail(index, `mountain edge ${e} has fold angle ${angle}`);
    if ((a === 'F' || a === 'B') && angle !== 0) fail(index, `${a} edge ${e} has fold angle ${angle}`);
  });
  // The library recomputes edges from the faces: they must be ours, boundary exactly where we say.
  const copy = FOLD.convert.deepCopy(frame);
  delete copy.edges_vertices; delete copy.edges_assignment; delete copy.edges_foldAngle;
  FOLD.convert.faces_vertices_to_edges(copy);
  const key = ([a, b]) => (a < b ? `${a}-${b}` : `${b}-${a}`);
  const ours = new Map(frame.edges_vertices.map((e, i) => [key(e), frame.edges_assignment[i]]));
  if (copy.edges_vertices.length !== ne) fail(index, `faces imply ${copy.edges_vertices.length} edges, the file has ${ne}`);
  copy.edges_vertices.forEach((e, i) => {
    if (!ours.has(key(e))) fail(index, `faces imply edge ${key(e)}, missing from edges_vertices`);
    const boundary = copy.edges_faces[i].filter((f) => f !== null && f !== undefined).length === 1;
    if (boundary !== (ours.get(key(e)) === 'B')) fail(index, `edge ${key(e)}: boundary ${boundary} but assignment ${ours.get(key(e))}`);
  });
  // Consistent orientation: an interior edge is walked in opposite directions by its two faces.
  const directed = new Map();
  frame.faces_vertices.forEach((face) => face.forEach((v, k) => {
    const d = `${v}>${face[(k + 1) % face.length]}`;
    directed.set(d, (directed.get(d) || 0) + 1);
  }));
  for (const [d, count] of directed) if (count > 1) fail(index, `faces are not consistently oriented at ${d}`);
  // Planar faces; counter-clockwise faces in a 2D crease pattern.
  frame.faces_vertices.forEach((face, f) => {
    const p = face.map((v) => { const c = frame.vertices_coords[v]; return [c[0], c[1], c[2] || 0]; });
    const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const n = cross(sub(p[1], p[0]), sub(p[p.length - 1], p[0]));
    const len = Math.hypot(...n);
    p.forEach((q) => {
      const off = Math.abs((n[0] * (q[0] - p[0][0]) + n[1] * (q[1] - p[0][1]) + n[2] * (q[2] - p[0][2])) / len);
      if (off > 1e-5) fail(index, `face ${f} is not planar (${off} mm)`);
    });
    if (frame.vertices_coords[0].length === 2) {
      let area = 0;
      p.forEach((q, k) => { const r = p[(k + 1) % p.length]; area += q[0] * r[1] - r[0] * q[1]; });
      if (!(area > 0)) fail(index, `face ${f} is not counter-clockwise`);
    }
  });
});

console.log(JSON.stringify({ ok: problems.length === 0, frames: frames.length, problems }));
process.exit(problems.length === 0 ? 0 : 1);
