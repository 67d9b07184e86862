// betty's plan viewer: the page script of viewer.html (render/viewer.h says what the page does
// and what it reports). It reads the plan from <script id="plan-data">, builds the scene with
// three.js (Z up, metres), and animates the plan's worlds. No network, no modules: it runs from
// a file opened offline.
//
// The script is one function only as its scope (a page opened from file:// has no modules): it
// runs once, section by section (renderer and camera, the environment, the region, the bodies
// and the actor, worlds and motion, labels, the page, the report, the animation), and each
// section's functions are short.
(function () {
  'use strict';

  const data = JSON.parse(document.getElementById('plan-data').textContent);
  const N = data.steps.length;
  const view = document.getElementById('view');
  const labelLayer = document.getElementById('labels');
  const report = { status: 'starting', errors: [], step: 0 };
  const SECONDS_PER_STEP = 1.6, DWELL = 0.35;  // a step's time; the part spent standing still

  function publish() {
    report.errors = window.bettyErrors.slice();
    report.status = report.errors.length ? 'error: ' + report.errors[0] : 'ok';
    document.getElementById('report').textContent = JSON.stringify(report);
    document.body.setAttribute('data-status', report.status);
  }

  // --- renderer, camera, lights -------------------------------------------------------------
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    window.bettyErrors.push('no WebGL: ' + (e && e.message ? e.message : e));
    publish();
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.insertBefore(renderer.domElement, labelLayer);
  const scene = new THREE.Scene();
  const BACKGROUND = [0xf4, 0xf6, 0xf8];
  scene.background = new THREE.Color(0xf4f6f8);

  const e = data.extent;
  const lo = new THREE.Vector3(e[0], e[1], e[2]), hi = new THREE.Vector3(e[3], e[4], e[5]);
  const centre = lo.clone().add(hi).multiplyScalar(0.5);
  const radius = Math.max(lo.distanceTo(hi) / 2, 0.05);
  const camera = new THREE.PerspectiveCamera(38, 1, radius / 200, radius * 200);
  camera.up.set(0, 0, 1);
  const viewDirection = new THREE.Vector3(-0.8, -1.15, 0.95).normalize();
  camera.position.copy(centre).addScaledVector(viewDirection, radius * 2.0);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.screenSpacePanning = true;
  controls.update();
  // A picture is drawn only when something changed (the camera, the step, the size): a large
  // scene costs nothing while nobody looks around.
  let dirty = true;
  controls.addEventListener('change', () => { dirty = true; });

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8070, 0.8));
  const sun = new THREE.DirectionalLight(0xffffff, 0.55);
  sun.position.copy(centre).add(new THREE.Vector3(-0.4, -0.7, 1.5).multiplyScalar(radius * 4));
  sun.target.position.copy(centre);
  scene.add(sun, sun.target);

  // A grid on the floor of the scene, 1, 2 or 5 times a power of ten a square.
  (function grid() {
    const span = Math.max(hi.x - lo.x, hi.y - lo.y) * 1.4;
    const p = Math.pow(10, Math.floor(Math.log10(span / 10)));
    const step = [1, 2, 5, 10].map((m) => m * p).find((s) => span / s <= 12);
    const divisions = Math.ceil(span / step);
    const g = new THREE.GridHelper(divisions * step, divisions, 0xb8bec4, 0xdde1e5);
    g.rotation.x = Math.PI / 2;
    g.position.set(Math.round(centre.x / step) * step, Math.round(centre.y / step) * step, lo.z);
    scene.add(g);
  })();

  // --- the environment: merged voxel boxes, instanced, in bands of height -------------------
  function shade(t) {  // dark low to light high, as in the storyboard's top view
    const a = [120, 106, 90], b = [222, 210, 190];
    return new THREE.Color((a[0] + t * (b[0] - a[0])) / 255, (a[1] + t * (b[1] - a[1])) / 255,
      (a[2] + t * (b[2] - a[2])) / 255);
  }
  const envLabels = [];
  (function environment() {
    const env = data.environment;
    if (!env) return;
    const text = atob(env.boxes);
    const bytes = new Uint8Array(text.length);
    for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    const dv = new DataView(bytes.buffer);
    const n = env.count, res = env.resolution, o = env.origin;
    const u16 = (i, k) => dv.getUint16(i * 12 + k * 2, true);
    let top = new Int32Array(n), zmin = Infinity, zmax = -Infinity;
    for (let i = 0; i < n; ++i) {
      top[i] = u16(i, 2) + u16(i, 5) + 1;
      zmin = Math.min(zmin, top[i]);
      zmax = Math.max(zmax, top[i]);
    }
    const BANDS = 8;
    const band = (i) => zmax === zmin ? BANDS - 1
      : Math.min(BANDS - 1, Math.floor((top[i] - zmin) * BANDS / (zmax - zmin + 1)));
    const counts = new Array(BANDS).fill(0);
    for (let i = 0; i < n; ++i) counts[band(i)]++;
    const unit = new THREE.BoxBufferGeometry(1, 1, 1);
    const meshes = counts.map((c, b) => {
      if (!c) return null;
      // A geometry of its own each: three.js r111 binds the instance attributes once for
      // consecutive draws of one geometry with one program, so bands sharing it would all be
      // drawn where the first band's boxes are.
      const m = new THREE.InstancedMesh(unit.clone(),
        new THREE.MeshLambertMaterial({ color: shade(BANDS > 1 ? b / (BANDS - 1) : 1) }), c);
      m.frustumCulled = false;  // the unit box's bounds are not the instances'
      m.userData.next = 0;
      scene.add(m);
      return m;
    });
    const M = new THREE.Matrix4();
    for (let i = 0; i < n; ++i) {
      const sx = u16(i, 3) + 1, sy = u16(i, 4) + 1, sz = u16(i, 5) + 1;
      M.makeScale(sx * res, sy * res, sz * res);
      M.setPosition((o[0] + u16(i, 0) + sx / 2) * res, (o[1] + u16(i, 1) + sy / 2) * res,
        (o[2] + u16(i, 2) + sz / 2) * res);
      const m = meshes[band(i)];
      m.setMatrixAt(m.userData.next++, M);
    }
    meshes.forEach((m) => { if (m) m.instanceMatrix.needsUpdate = true; });
    for (const l of env.labels) {
      const b = l.box;
      envLabels.push({ div: label(l.name, 'env'),
        at: new THREE.Vector3((b[0] + b[3]) / 2, b[1], b[5]) });
    }
  })();

  // --- the actor's region ---------------------------------------------------------------------
  for (const r of data.region) {
    const size = new THREE.Vector3(r[3] - r[0], r[4] - r[1], r[5] - r[2]);
    const g = new THREE.BoxBufferGeometry(size.x, size.y, size.z);
    const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g),
      new THREE.LineBasicMaterial({ color: 0x4a7ab5 }));
    const fill = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: 0x4a7ab5,
      transparent: true, opacity: 0.06, depthWrite: false }));
    for (const o of [edges, fill]) {
      o.position.set((r[0] + r[3]) / 2, (r[1] + r[4]) / 2, (r[2] + r[5]) / 2);
      scene.add(o);
    }
  }

  // --- bodies and the actor -------------------------------------------------------------------
  function capsule(r, length) {  // along x, centred; `length` is the cylindrical part's
    const points = [], seg = 10;
    for (let i = 0; i <= seg; ++i) {
      const a = -Math.PI / 2 + (i / seg) * (Math.PI / 2);
      points.push(new THREE.Vector2(r * Math.cos(a), -length / 2 + r * Math.sin(a)));
    }
    for (let i = 0; i <= seg; ++i) {
      const a = (i / seg) * (Math.PI / 2);
      points.push(new THREE.Vector2(r * Math.cos(a), length / 2 + r * Math.sin(a)));
    }
    const g = new THREE.LatheBufferGeometry(points, 24);
    g.rotateZ(-Math.PI / 2);  // the lathe's y axis onto x
    return g;
  }
  // A shape's geometry, grown by `d` all round (the halo of a held body).
  function geometry(s, d) {
    switch (s.kind) {
      case 'box': return new THREE.BoxBufferGeometry(s.size[0] + 2 * d, s.size[1] + 2 * d, s.size[2] + 2 * d);
      case 'sphere': return new THREE.SphereBufferGeometry(s.radius + d, 32, 20);
      case 'cylinder': {
        const g = new THREE.CylinderBufferGeometry(s.radius + d, s.radius + d, s.length + 2 * d, 32);
        g.rotateZ(-Math.PI / 2);
        return g;
      }
      case 'capsule': return capsule(s.radius + d, s.length);
      case 'mesh': {
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(s.vertices, 3));
        g.setIndex(s.triangles);
        g.computeVertexNormals();
        if (d > 0) g.scale(1.08, 1.08, 1.08);
        return g;
      }
    }
    throw new Error('unknown shape ' + s.kind);
  }
  function label(text, kind) {
    const div = document.createElement('div');
    div.className = 'label' + (kind ? ' ' + kind : '');
    div.textContent = text;
    labelLayer.appendChild(div);
    return div;
  }

  // Seen through: where something is in front of a body (a stick shut in a tube), it is drawn
  // again there, flat and paler, over what hides it. The ghost is drawn after everything opaque
  // and only where its depth is greater than what was drawn (pulled a little towards the camera,
  // so that it never shows on the body's own visible surface); the x-ray box turns it off.
  function ghostMaterial(colour) {
    return new THREE.MeshBasicMaterial({ color: new THREE.Color(colour), transparent: true,
      opacity: 0.6, depthWrite: false, depthFunc: THREE.GreaterDepth, polygonOffset: true,
      polygonOffsetFactor: -1, polygonOffsetUnits: -4 });
  }
  const ghosts = [];
  const bodies = data.bodies.map((b) => {
    const group = new THREE.Group();
    const material = new THREE.MeshLambertMaterial({ color: new THREE.Color(b.colour),
      side: THREE.DoubleSide });
    const shape = geometry(b.shape, 0);
    group.add(new THREE.Mesh(shape, material));
    const ghost = new THREE.Mesh(shape, ghostMaterial(b.colour));
    ghost.renderOrder = 2;
    ghosts.push(ghost);
    group.add(ghost);
    // Held: a red halo around it (its back faces, grown), and a red dot where it is held.
    const halo = new THREE.Mesh(geometry(b.shape, Math.max(0.0015, 0.35 * b.thickness)),
      new THREE.MeshBasicMaterial({ color: 0xd62728, side: THREE.BackSide, transparent: true, opacity: 0.55 }));
    halo.visible = false;
    group.add(halo);
    const grip = new THREE.Mesh(new THREE.SphereBufferGeometry(Math.max(0.0025, b.thickness * 0.8), 16, 10),
      new THREE.MeshBasicMaterial({ color: 0xd62728 }));
    grip.visible = false;
    group.add(grip);
    scene.add(group);
    return { data: b, group, halo, grip, div: label(b.name) };
  });

  const actor = (function () {
    const a = data.actor, group = new THREE.Group();
    // An arm: its link shapes, each placed by the world's link poses; a crow: head and beak.
    const links = (a.links || []).map((l) => {
      const mesh = new THREE.Mesh(geometry(l.shape, 0),
        new THREE.MeshLambertMaterial({ color: 0x8a8f98 }));
      scene.add(mesh);
      return mesh;
    });
    if (!links.length) {
      group.add(new THREE.Mesh(new THREE.SphereBufferGeometry(a.head_radius, 32, 20),
        new THREE.MeshLambertMaterial({ color: 0x3b3b3b })));
      const beak = new THREE.Mesh(capsule(Math.max(a.beak_radius, 0.0005), a.beak_reach),
        new THREE.MeshLambertMaterial({ color: 0x161616 }));
      beak.position.x = a.beak_reach / 2;
      group.add(beak);
    }
    scene.add(group);
    return { group, links, div: label(a.name), radius: links.length ? 0.03 : a.head_radius };
  })();

  // --- worlds and motion ----------------------------------------------------------------------
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
  function setPose(object, p, q, f) {  // p, q: [x, y, z, qw, qx, qy, qz], blended by f
    if (!q || f <= 0) {
      object.position.set(p[0], p[1], p[2]);
      object.quaternion.set(p[4], p[5], p[6], p[3]);
      return;
    }
    object.position.set(p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1]), p[2] + f * (q[2] - p[2]));
    qa.set(p[4], p[5], p[6], p[3]);
    qb.set(q[4], q[5], q[6], q[3]);
    object.quaternion.copy(qa).slerp(qb, f);
  }
  // The worlds a step passes through: before, its trajectory's, after.
  function waypoints(k) {
    return [data.worlds[k]].concat(data.trajectories[k] || [], [data.worlds[k + 1]]);
  }
  let shown = -1;
  function show(t) {
    t = Math.max(0, Math.min(N, t));
    let k = Math.min(Math.floor(t), N), f = t - k;
    if (k === N) f = 0;
    let a = data.worlds[k], b = null, g = 0;
    if (f > 0) {
      const w = waypoints(k), m = w.length - 1, u = f * m, i = Math.min(Math.floor(u), m - 1);
      a = w[i];
      b = w[i + 1];
      g = u - i;
    }
    setPose(actor.group, a.actor, b && b.actor, g);
    actor.links.forEach((mesh, i) => setPose(mesh, a.links[i], b && b.links[i], g));
    const held = data.worlds[f >= 1 ? k + 1 : k].held;
    bodies.forEach((body, i) => {
      setPose(body.group, a.bodies[i], b && b.bodies[i], g);
      const by = held[i];
      body.halo.visible = !!by;
      body.grip.visible = !!by;
      const frame = body.data.frames[by === data.actor.name ? 'handle' : 'hook'];
      if (by && frame) body.grip.position.set(frame[0], frame[1], frame[2]);
      body.div.textContent = body.data.name + (by ? ' (held by ' + by + ')' : '');
      body.div.className = 'label' + (by ? ' held' : '');
    });
    slider.value = t;
    time = t;
    dirty = true;
    const current = k;
    if (current !== shown) {
      planItems.forEach((li, i) => {
        li.classList.toggle('current', i === current);
        li.classList.toggle('done', i < current);
      });
      shown = current;
      const li = planItems[current];
      if (li && li.scrollIntoView) li.scrollIntoView({ block: 'nearest' });
    }
    const status = document.getElementById('status');
    if (k === N) {
      status.textContent = 'The final world: the goal holds. Plan cost ' + data.cost + '.';
    } else if (f === 0) {
      status.textContent = 'The world before step ' + (k + 1) + ' of ' + N + '.';
    } else {
      status.textContent = 'Step ' + (k + 1) + ' of ' + N + ' in motion' +
        (data.trajectories[k].length ? ', along its trajectory.'
          : ': the plan has no trajectory, so the poses before and after are blended straight.');
    }
  }

  // --- labels on the canvas -------------------------------------------------------------------
  const v3 = new THREE.Vector3();
  function place(div, x, y, z) {
    v3.set(x, y, z).project(camera);
    if (v3.z > 1 || v3.z < -1) {
      div.style.display = 'none';
      return;
    }
    div.style.display = '';
    div.style.left = ((v3.x + 1) / 2 * view.clientWidth).toFixed(1) + 'px';
    div.style.top = ((1 - v3.y) / 2 * view.clientHeight - 4).toFixed(1) + 'px';
  }
  function placeLabels() {
    bodies.forEach((b) => {
      const p = b.group.position;
      place(b.div, p.x, p.y, p.z + b.data.lift);
    });
    const a = actor.group.position;
    place(actor.div, a.x, a.y, a.z + actor.radius * 1.2);
    envLabels.forEach((l) => place(l.div, l.at.x, l.at.y, l.at.z));
    // Labels that would cover one another move up, a line at a time; one that still would after
    // eight lines is hidden (the actor's and the bodies' are placed first).
    const taken = [];
    let hidden = 0;
    for (const div of [actor.div].concat(bodies.map((b) => b.div), envLabels.map((l) => l.div))) {
      if (div.style.display === 'none') continue;
      const w = div.offsetWidth, h = div.offsetHeight, x = parseFloat(div.style.left);
      let y = parseFloat(div.style.top);
      const hits = (r) => Math.abs(r.x - x) * 2 < r.w + w && Math.abs(r.y - y) < (r.h + h) / 2;
      for (let k = 0; k < 8 && taken.some(hits); ++k) y -= h;
      if (taken.some(hits)) {
        div.style.display = 'none';
        ++hidden;
        continue;
      }
      div.style.top = y.toFixed(1) + 'px';
      taken.push({ x, y, w, h });
    }
    report.hiddenLabels = hidden;
  }

  // --- the page around it ---------------------------------------------------------------------
  document.getElementById('title').textContent = data.problem || 'plan';
  document.getElementById('subtitle').textContent = data.domain + ' \u00b7 ' + N + ' steps \u00b7 cost ' + data.cost +
    (data.environment ? ' \u00b7 ' + data.environment.leaves + ' voxels in ' + data.environment.count + ' boxes' : '');
  const planList = document.getElementById('plan');
  const planItems = data.steps.concat(['goal reached (cost ' + data.cost + ')']).map((text, i) => {
    const li = document.createElement('li');
    const n = document.createElement('span');
    n.className = 'n';
    n.textContent = i < N ? String(i + 1) : '';
    li.appendChild(n);
    li.appendChild(document.createTextNode(text));
    li.addEventListener('click', () => { pause(); show(i); });
    planList.appendChild(li);
    return li;
  });
  const slider = document.getElementById('slider');
  slider.max = String(N);
  let time = 0, playing = false;
  const playButton = document.getElementById('play');
  function pause() {
    playing = false;
    playButton.innerHTML = '&#x25B6; play';
  }
  function play() {
    if (time >= N) time = 0;
    playing = true;
    playButton.innerHTML = '|| pause';
  }
  playButton.addEventListener('click', () => (playing ? pause() : play()));
  slider.addEventListener('input', () => { pause(); show(parseFloat(slider.value)); });
  document.getElementById('first').addEventListener('click', () => { pause(); show(0); });
  document.getElementById('last').addEventListener('click', () => { pause(); show(N); });
  document.getElementById('prev').addEventListener('click', () => { pause(); show(Math.ceil(time) - 1); });
  document.getElementById('next').addEventListener('click', () => { pause(); show(Math.floor(time) + 1); });
  window.addEventListener('keydown', (ev) => {
    if (ev.key === 'ArrowLeft') { pause(); show(Math.ceil(time) - 1); }
    else if (ev.key === 'ArrowRight') { pause(); show(Math.floor(time) + 1); }
    else if (ev.key === ' ') { ev.preventDefault(); playing ? pause() : play(); }
    else return;
  });

  function resize() {
    const w = Math.max(view.clientWidth, 1), h = Math.max(view.clientHeight, 1);
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener('resize', resize);
  resize();

  const xray = document.getElementById('xray');
  function setXray(on) {
    xray.checked = on;
    ghosts.forEach((g) => { g.visible = on; });
    report.xray = on;
    dirty = true;
  }
  xray.addEventListener('change', () => setXray(xray.checked));
  setXray(!/(^#|&)noxray\b/.test(window.location.hash));

  // The step the URL asks for (#step=3, #step=last), else the first world.
  const asked = /step=(last|\d+)/.exec(window.location.hash);
  show(asked ? (asked[1] === 'last' ? N : parseInt(asked[1], 10)) : 0);
  if (/(^#|&)play\b/.test(window.location.hash)) play();
  renderer.render(scene, camera);
  placeLabels();
  dirty = false;

  // --- the report of the first picture ---------------------------------------------------------
  (function selfReport() {
    const gl = renderer.getContext();
    const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const pixels = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    let nonblank = 0, hash = 2166136261;
    for (let i = 0; i < pixels.length; i += 4) {
      if (Math.abs(pixels[i] - BACKGROUND[0]) + Math.abs(pixels[i + 1] - BACKGROUND[1]) +
          Math.abs(pixels[i + 2] - BACKGROUND[2]) > 24) nonblank++;
      hash = Math.imul(hash ^ pixels[i] ^ (pixels[i + 1] << 8) ^ (pixels[i + 2] << 16), 16777619) >>> 0;
    }
    const error = gl.getError();
    if (error !== gl.NO_ERROR) window.bettyErrors.push('WebGL error ' + error);
    const rect = renderer.domElement.getBoundingClientRect();
    report.step = time;
    report.nonblank = nonblank / (w * h);
    report.hash = hash.toString(16);
    report.canvas = [rect.left, rect.top, rect.width, rect.height];
    report.three = THREE.REVISION;
    // The labels shown, as boxes on the page (CSS px).
    report.labels = Array.from(labelLayer.children).filter((d) => d.style.display !== 'none')
      .map((d) => {
        const r = d.getBoundingClientRect();
        return [d.textContent].concat([r.left, r.top, r.right, r.bottom]
          .map((v) => Math.round(v * 10) / 10));
      });
    report.bodies = {};
    bodies.forEach((b) => {
      let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
      const r = b.data.radius;
      for (let c = 0; c < 8; ++c) {
        v3.set(c & 1 ? r : -r, c & 2 ? r : -r, c & 4 ? r : -r).add(b.group.position).project(camera);
        const x = (v3.x + 1) / 2 * rect.width, y = (1 - v3.y) / 2 * rect.height;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
      report.bodies[b.data.name] = [x0, y0, x1, y1].map((v) => Math.round(v * 10) / 10);
    });
    publish();
  })();

  // --- the animation --------------------------------------------------------------------------
  let last = performance.now(), errorsSeen = window.bettyErrors.length, dwell = 0;
  function frame(now) {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    if (playing) {
      // Stand still a moment at each world, then move through the step.
      const k = Math.floor(time);
      let t = time;
      if (t === k && dwell < DWELL) {
        dwell += dt;
      } else {
        t = time + dt / (SECONDS_PER_STEP - DWELL);
        if (Math.floor(t) > k) {
          t = k + 1;
          dwell = 0;
        }
      }
      if (t >= N) {
        t = N;
        pause();
      }
      show(t);
    }
    if (dirty) {
      dirty = false;
      renderer.render(scene, camera);
      placeLabels();
    }
    if (window.bettyErrors.length !== errorsSeen) {
      errorsSeen = window.bettyErrors.length;
      publish();
    }
    requestAnimationFrame(frame);
  }
  requestAnimationFrame(frame);
})();
