// The tenon viewer: draws a scene document (docs/viewer.md) with three.js.
//
// Every shape arrives posed in the world from the C++ side (the robot model, the parts and the
// obstacles the planner checks); this script only puts given shapes at given poses, and never
// models a robot itself. World z is up; lengths in metres, angles in radians.
(function () {
  'use strict';

  const doc = JSON.parse(document.getElementById('tenon-scene').textContent);
  const hasPlan = doc.plan !== null;
  const hasDomains = doc.domains !== null;
  const ALL = -1;  // the timeline position that shows every operation at once

  const COLOURS = {
    background: 0xf4f5f7,
    floor: 0xe9e6df,
    grid: 0xd3cfc5,
    obstacle: 0xa39e93,
    base: 0xe8731a,
    arm: 0xf39a2e,
    gripper: 0x3d3f42,
    ghost: 0xe8731a,
    highlight: 0x3a2a00,
    edge: 0x24292f,
  };

  // ---- Small helpers -------------------------------------------------------------------------

  function readFragment(hash) {
    const result = {};
    hash.replace(/^#/, '').split('&').filter(Boolean).forEach(function (item) {
      const at = item.indexOf('=');
      const key = decodeURIComponent(at < 0 ? item : item.slice(0, at));
      result[key] = at < 0 ? '' : decodeURIComponent(item.slice(at + 1));
    });
    return result;
  }

  // el('td', {class: 'x'}, 'text', child): DOM nodes without innerHTML, so that no name from a
  // problem file is ever read as markup.
  function el(tag, attributes) {
    const node = document.createElement(tag);
    Object.keys(attributes || {}).forEach(function (key) { node.setAttribute(key, attributes[key]); });
    for (let i = 2; i < arguments.length; ++i) {
      const child = arguments[i];
      if (child === null || child === undefined) continue;
      node.appendChild(typeof child === 'string' ? document.createTextNode(child) : child);
    }
    return node;
  }

  function swatch(colour) {
    const node = el('span', {class: 'swatch'});
    node.style.background = colour;
    return node;
  }

  function table(rows) {
    return el.apply(null, ['table', {class: 'kv'}].concat(rows.map(function (row) {
      return el('tr', {}, el('td', {}, row[0]), el('td', {}, row[1]));
    })));
  }

  function fixed(value, digits) { return Number(value).toFixed(digits); }
  function degrees(radians) { return fixed(radians * 180 / Math.PI, 1) + '\u00b0'; }
  function plural(count, noun) { return count + ' ' + noun + (count === 1 ? '' : 's'); }

  function applyPose(object, pose) {
    object.position.set(pose[0], pose[1], pose[2]);
    object.quaternion.set(pose[4], pose[5], pose[6], pose[3]);
  }

  const operations = doc.operations;
  const assemblyName = function (a) { return doc.assemblies[a].name; };
  const assemblyColour = function (a) { return doc.assemblies[a].colour; };
  const inputColour = function (o, i) { return assemblyColour(operations[o].inputs[i].assembly); };

  // The sequential pairs around each operation: into it (by consumer input) and out of it.
  const pairsInto = operations.map(function () { return []; });
  const pairsOutOf = operations.map(function () { return []; });
  doc.sequential_pairs.forEach(function (pair) {
    pairsInto[pair.consumer].push(pair);
    pairsOutOf[pair.producer].push(pair);
  });

  // ---- three.js set-up -----------------------------------------------------------------------

  const params = readFragment(window.location.hash);
  const renderMode = params.render === '1';
  if (renderMode) document.body.classList.add('render');
  // A still picture has a fixed size: a headless browser may size its window only after the page
  // has drawn, and a canvas stretched to the final size would distort the picture.
  const pictureSize = /^(\d+)x(\d+)$/.exec(params.size || '');
  if (pictureSize) {
    const app = document.getElementById('app');
    app.style.width = pictureSize[1] + 'px';
    app.style.height = pictureSize[2] + 'px';
  }

  const canvas = document.getElementById('canvas');
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFSoftShadowMap;

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(COLOURS.background);
  const camera = new THREE.PerspectiveCamera(30, 1, 0.01, 1000);
  camera.up.set(0, 0, 1);  // before the controls are made: they orbit about camera.up
  const controls = new THREE.OrbitControls(camera, canvas);
  controls.screenSpacePanning = true;
  controls.enableKeys = false;  // the arrow keys step through the timeline

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8a80, 0.7));
  const sun = new THREE.DirectionalLight(0xffffff, 0.7);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  sun.shadow.bias = -0.0005;
  scene.add(sun);
  scene.add(sun.target);

  // ---- Geometry from the document ------------------------------------------------------------

  const geometries = [];
  const edges = [];

  function makeGeometry(shape) {
    if (shape.type === 'box') return new THREE.BoxBufferGeometry(shape.size[0], shape.size[1], shape.size[2]);
    if (shape.type === 'cylinder') {
      // three.js cylinders run along y; ours along z.
      const cylinder = new THREE.CylinderBufferGeometry(shape.radius, shape.radius, shape.length, 32);
      cylinder.rotateX(Math.PI / 2);
      return cylinder;
    }
    if (shape.type === 'sphere') return new THREE.SphereBufferGeometry(shape.radius, 32, 16);
    const mesh = new THREE.BufferGeometry();
    mesh.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices, 3));
    mesh.setIndex(shape.triangles);
    const flat = mesh.toNonIndexed();
    flat.computeVertexNormals();
    return flat;
  }

  function geometryOf(index) {
    if (!geometries[index]) geometries[index] = makeGeometry(doc.shapes[index]);
    return geometries[index];
  }

  function edgesOf(index) {
    if (!edges[index]) edges[index] = new THREE.EdgesGeometry(geometryOf(index), 25);
    return edges[index];
  }

  const edgeMaterial = new THREE.LineBasicMaterial({color: COLOURS.edge, transparent: true, opacity: 0.35});

  function solid(colour, options) {
    return new THREE.MeshStandardMaterial(Object.assign({color: colour, roughness: 0.6, metalness: 0.05}, options || {}));
  }

  // A mesh of shape `index` at world pose `pose`; `owner` is what hovering it tells about.
  function primitiveMesh(index, pose, material, owner, withEdges) {
    const mesh = new THREE.Mesh(geometryOf(index), material);
    applyPose(mesh, pose);
    mesh.castShadow = !material.transparent;
    mesh.receiveShadow = !material.transparent;
    mesh.userData.owner = owner;
    if (withEdges) mesh.add(new THREE.LineSegments(edgesOf(index), edgeMaterial));
    return mesh;
  }

  // ---- Robots, parts, ghosts -------------------------------------------------------------------

  function robotMaterials(ghost) {
    if (ghost) {
      const glass = solid(COLOURS.ghost, {transparent: true, opacity: 0.18, depthWrite: false});
      return {base: glass, arm: glass, palm: glass, finger: glass};
    }
    const gripper = solid(COLOURS.gripper);
    return {base: solid(COLOURS.base), arm: solid(COLOURS.arm), palm: gripper, finger: gripper};
  }

  // Every collision primitive of every body, at the world pose the document gives, in the
  // document's order (robot_model.bodies, then each body's primitives).
  function buildRobot(robot, owner, ghost) {
    const group = new THREE.Group();
    group.userData = owner;
    const materials = robotMaterials(ghost);
    let k = 0;
    doc.robot_model.bodies.forEach(function (body) {
      body.primitives.forEach(function (primitive) {
        const mesh = primitiveMesh(primitive.shape, robot.primitives[k++], materials[body.role], owner, !ghost);
        mesh.userData.body = body.name;
        group.add(mesh);
      });
    });
    group.userData.materials = materials;
    return group;
  }

  function buildPart(placed, o) {
    const group = new THREE.Group();
    const owner = {kind: 'part', operation: o, input: placed.input, part: placed.part};
    group.userData = owner;
    const material = solid(inputColour(o, placed.input), {roughness: 0.45});
    doc.parts[placed.part].primitives.forEach(function (primitive, k) {
      group.add(primitiveMesh(primitive.shape, placed.primitives[k], material, owner, true));
    });
    return group;
  }

  // A ring on the floor round the robot's base in the colour of what it holds.
  function baseRing(robot, colour) {
    const ring = new THREE.Mesh(new THREE.RingBufferGeometry(0.31, 0.34, 48),
                                new THREE.MeshBasicMaterial({color: colour, side: THREE.DoubleSide}));
    ring.position.set(robot.base.x, robot.base.y, doc.floor.height + 0.003);
    ring.userData.fits = true;  // in the picture, though not something to hover over
    return ring;
  }

  const operationGroups = [];

  function buildOperation(o) {
    const group = new THREE.Group();
    group.userData = {kind: 'operation', operation: o};
    operations[o].parts.forEach(function (placed) { group.add(buildPart(placed, o)); });
    operations[o].inputs.forEach(function (input, i) {
      if (!input.robot) return;
      group.add(buildRobot(input.robot, {kind: 'robot', operation: o, input: i}, false));
      group.add(baseRing(input.robot, inputColour(o, i)));
    });
    if (!renderMode) {  // the operation's frame, for whoever checks poses; not in pictures
      const frame = new THREE.AxesHelper(0.15);
      applyPose(frame, operations[o].X_WO);
      frame.userData.decoration = true;
      group.add(frame);
    }
    group.visible = false;
    scene.add(group);
    return group;
  }

  function operationGroup(o) {
    if (!operationGroups[o]) operationGroups[o] = buildOperation(o);
    return operationGroups[o];
  }

  function buildObstacles() {
    const material = solid(COLOURS.obstacle, {roughness: 0.8});
    doc.obstacles.forEach(function (obstacle, b) {
      const owner = {kind: 'obstacle', obstacle: b};
      obstacle.primitives.forEach(function (primitive) {
        scene.add(primitiveMesh(primitive.shape, primitive.X_WS, material, owner, true));
      });
    });
  }

  // The bounding box of everything in the document, from the poses alone (nothing built).
  function sceneBounds() {
    const box = new THREE.Box3();
    const add = function (pose) { box.expandByPoint(new THREE.Vector3(pose[0], pose[1], pose[2])); };
    doc.obstacles.forEach(function (obstacle) { obstacle.primitives.forEach(function (p) { add(p.X_WS); }); });
    operations.forEach(function (operation) {
      operation.parts.forEach(function (placed) { placed.primitives.forEach(add); });
      operation.inputs.forEach(function (input) { if (input.robot) input.robot.primitives.forEach(add); });
    });
    if (box.isEmpty()) box.expandByPoint(new THREE.Vector3(0, 0, doc.floor.height));
    box.expandByScalar(0.4);
    return box;
  }

  // A floor far larger than the scene (fog hides its edge) and a 0.5 m grid over the scene.
  function buildFloor(bounds) {
    const z = doc.floor.height;
    const centre = bounds.getCenter(new THREE.Vector3());
    // Pushed back in depth, so that the grid and the rings just above it win on any depth buffer.
    const material = solid(COLOURS.floor, {roughness: 0.95, polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 8});
    const floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(400, 400), material);
    floor.position.set(centre.x, centre.y, z - 0.001);
    floor.receiveShadow = true;
    floor.userData.decoration = true;
    scene.add(floor);
    const step = 0.5, lines = [];
    const x0 = Math.floor(bounds.min.x / step - 2) * step, x1 = Math.ceil(bounds.max.x / step + 2) * step;
    const y0 = Math.floor(bounds.min.y / step - 2) * step, y1 = Math.ceil(bounds.max.y / step + 2) * step;
    // Short segments: a software rasterizer drops a whole line that passes behind the camera.
    for (let x = x0; x <= x1 + 1e-9; x += step) {
      for (let y = y0; y < y1 - 1e-9; y += step) lines.push(x, y, z, x, y + step, z);
    }
    for (let y = y0; y <= y1 + 1e-9; y += step) {
      for (let x = x0; x < x1 - 1e-9; x += step) lines.push(x, y, z, x + step, y, z);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(lines, 3));
    const grid = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({color: COLOURS.grid}));
    grid.userData.decoration = true;
    scene.add(grid);
  }

  // ---- Ghosts: a sample of one variable's domain -----------------------------------------------

  const ghostVariables = [];  // {operation, input}
  operations.forEach(function (operation, o) {
    operation.inputs.forEach(function (input, i) {
      if (input.variable && input.variable.ghosts && input.variable.ghosts.length > 0) {
        ghostVariables.push({operation: o, input: i});
      }
    });
  });
  let ghostGroup = null;
  let ghostChoice = -1;

  function showGhosts(choice) {
    if (ghostGroup) scene.remove(ghostGroup);
    ghostGroup = null;
    ghostChoice = choice;
    document.getElementById('ghosts').value = String(choice);
    if (choice < 0) return;
    const chosen = ghostVariables[choice];
    if (current !== chosen.operation) show(chosen.operation);
    ghostGroup = new THREE.Group();
    const variable = operations[chosen.operation].inputs[chosen.input].variable;
    variable.ghosts.forEach(function (ghost, k) {
      const owner = {kind: 'ghost', operation: chosen.operation, input: chosen.input, ghost: k};
      ghostGroup.add(buildRobot(ghost, owner, true));
    });
    scene.add(ghostGroup);
    render();
  }

  function fillGhostChoices() {
    if (ghostVariables.length === 0) return;
    document.getElementById('ghost-section').hidden = false;
    const select = document.getElementById('ghosts');
    select.appendChild(el('option', {value: '-1'}, 'none'));
    ghostVariables.forEach(function (choice, k) {
      const variable = operations[choice.operation].inputs[choice.input].variable;
      select.appendChild(el('option', {value: String(k)},
        variable.name + ' (' + variable.ghosts.length + ' of ' + variable.domain_size + ')'));
    });
    select.addEventListener('change', function () { showGhosts(Number(select.value)); });
  }

  // ---- Labels over the robots ------------------------------------------------------------------

  const labelLayer = document.getElementById('labels');
  let labels = [];  // {node, anchor: Vector3}
  let labelsOn = params.labels !== '0';

  function transferOut(o, i) {
    return pairsOutOf[o].find(function (pair) { return pair.kind === 'transfer' && pair.via_input === i; });
  }
  function pairInto(o, i) {
    return pairsInto[o].find(function (pair) { return pair.consumer_input === i; });
  }

  // What the robot holds; "regrasped" when it took a new grasp of an assembly that came from an
  // earlier operation, and where it carries the assembly when it keeps its grasp (a transfer).
  function robotLabel(o, i) {
    const node = el('div', {class: 'label'}, assemblyName(operations[o].inputs[i].assembly));
    node.style.borderLeftColor = inputColour(o, i);
    const into = pairInto(o, i);
    if (into && into.kind === 'regrasp') node.appendChild(el('span', {class: 'regrasp'}, ' regrasped'));
    const out = transferOut(o, i);
    if (out) node.appendChild(el('span', {class: 'transfer'}, ' \u2192 ' + operations[out.consumer].name));
    return node;
  }

  function makeLabels() {
    labels.forEach(function (label) { labelLayer.removeChild(label.node); });
    labels = [];
    visibleOperations().forEach(function (o) {
      operationGroup(o).children.forEach(function (child) {
        if (child.userData.kind !== 'robot') return;
        const box = new THREE.Box3().setFromObject(child);
        const anchor = new THREE.Vector3((box.min.x + box.max.x) / 2, (box.min.y + box.max.y) / 2, box.max.z + 0.03);
        const node = robotLabel(o, child.userData.input);
        labelLayer.appendChild(node);
        labels.push({node: node, anchor: anchor});
      });
    });
  }

  function placeLabels() {
    const width = view.clientWidth, height = view.clientHeight;
    labels.forEach(function (label) {
      const p = label.anchor.clone().project(camera);
      const hidden = !labelsOn || p.z > 1 || Math.abs(p.x) > 1.1 || Math.abs(p.y) > 1.1;
      label.node.classList.toggle('hidden', hidden);
      label.node.style.left = ((p.x + 1) / 2 * width) + 'px';
      label.node.style.top = ((1 - p.y) / 2 * height) + 'px';
    });
  }

  // ---- Drawing and the camera ------------------------------------------------------------------

  let firstDrawMs = null;

  function render() {
    renderer.render(scene, camera);
    placeLabels();
    if (firstDrawMs === null) firstDrawMs = performance.now();
  }

  function resize() {
    const width = Math.max(1, view.clientWidth), height = Math.max(1, view.clientHeight);
    renderer.setSize(width, height, false);
    camera.aspect = width / height;
    camera.updateProjectionMatrix();
  }

  // The camera's direction from the target: azimuth from +x toward +y, elevation above the floor.
  function direction(azimuthDeg, elevationDeg) {
    const az = azimuthDeg * Math.PI / 180, el = elevationDeg * Math.PI / 180;
    return new THREE.Vector3(Math.cos(el) * Math.cos(az), Math.cos(el) * Math.sin(az), Math.sin(el));
  }

  const cameraParams = (params.camera || '').split(',').filter(Boolean).map(Number);
  const startDirection = cameraParams.length >= 2 ? direction(cameraParams[0], cameraParams[1]) : direction(-120, 35);
  const fixedDistance = cameraParams.length >= 3 ? cameraParams[2] : null;

  // The sun shines from behind the camera's left shoulder, high up, so that the faces in view are
  // lit and the shadows fall away from the camera.
  function placeSun(sphere, towards) {
    const r = Math.max(sphere.radius, 0.5);
    const azimuth = Math.atan2(towards.y, towards.x) * 180 / Math.PI;
    sun.target.position.copy(sphere.center);
    sun.position.copy(sphere.center).add(direction(azimuth - 35, 58).multiplyScalar(3 * r));
    const shadow = sun.shadow.camera;
    shadow.left = shadow.bottom = -1.5 * r;
    shadow.right = shadow.top = 1.5 * r;
    shadow.near = 0.1 * r;
    shadow.far = 6 * r;
    shadow.updateProjectionMatrix();
  }

  function boxCorners(box, matrix) {
    const corners = [];
    for (let corner = 0; corner < 8; ++corner) {
      const p = new THREE.Vector3(corner & 1 ? box.max.x : box.min.x, corner & 2 ? box.max.y : box.min.y,
                                  corner & 4 ? box.max.z : box.min.z);
      corners.push(matrix ? p.applyMatrix4(matrix) : p);
    }
    return corners;
  }

  // The corners of every primitive drawn (not of their common bounding box, whose far corners
  // would leave the picture mostly empty).
  function cornersOf(objects) {
    scene.updateMatrixWorld(true);
    const points = [];
    objects.forEach(function (root) {
      root.traverse(function (object) {
        if (!object.isMesh || !(object.userData.owner || object.userData.fits)) return;
        if (object.userData.fits) {  // a ring: its own vertices, not its box's far corners
          const position = object.geometry.attributes.position;
          for (let k = 0; k < position.count; ++k) points.push(new THREE.Vector3().fromBufferAttribute(position, k).applyMatrix4(object.matrixWorld));
          return;
        }
        if (!object.geometry.boundingBox) object.geometry.computeBoundingBox();
        Array.prototype.push.apply(points, boxCorners(object.geometry.boundingBox, object.matrixWorld));
      });
    });
    return points;
  }

  // The part of the view (in normalized device coordinates, -1 to 1) the fitted points may fill:
  // a margin all round, room for the labels over the highest robots, and none of the caption (in
  // a still picture) or of the timeline (on the page).
  function fitWindow() {
    const height = Math.max(1, view.clientHeight);
    const top = 30 + (renderMode ? document.getElementById('caption').offsetHeight + 4 : 0);
    const bottom = renderMode ? 0 : document.getElementById('timeline-bar').offsetHeight + 8;
    return {x: 0.9, yLow: -0.9 + 2 * bottom / height, yHigh: 0.9 - 2 * top / height};
  }

  // Looks along -towards (unit) at the points from the nearest distance at which they all fit in
  // the window, centred in it: a bisection between nothing and their bounding sphere's distance.
  function fitPoints(points, towards) {
    const sphere = new THREE.Sphere().setFromPoints(points);
    const tanV = Math.tan(camera.fov * Math.PI / 360), tanH = tanV * camera.aspect;
    const right = new THREE.Vector3().crossVectors(camera.up, towards);
    if (right.lengthSq() < 1e-12) right.set(1, 0, 0);
    right.normalize();
    const up = new THREE.Vector3().crossVectors(towards, right);
    const window_ = fitWindow();
    const yMiddle = (window_.yLow + window_.yHigh) / 2, yHalf = (window_.yHigh - window_.yLow) / 2;
    // How much of the window the points fill from `distance` (1: just all of it), once centred.
    const filled = function (centre, distance) {
      let share = 0;
      for (let round = 0; round < 4; ++round) {
        const eye = centre.clone().addScaledVector(towards, distance);
        let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
        for (const p of points) {
          const d = eye.clone().sub(p), depth = d.dot(towards);
          if (depth <= 1e-6) return Infinity;
          const x = -d.dot(right) / (depth * tanH), y = -d.dot(up) / (depth * tanV);
          x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
        }
        centre.addScaledVector(right, (x0 + x1) / 2 * distance * tanH)
              .addScaledVector(up, ((y0 + y1) / 2 - yMiddle) * distance * tanV);
        share = Math.max((x1 - x0) / 2 / window_.x, (y1 - y0) / 2 / yHalf);
      }
      return share;
    };
    let near = 0, far = Math.max(sphere.radius, 0.3) / Math.sin(Math.atan(Math.min(tanV, tanH)) * Math.min(window_.x, yHalf));
    let centre = sphere.center.clone();
    for (let step = 0; step < 30; ++step) {
      const middle = (near + far) / 2, trial = centre.clone();
      if (filled(trial, middle) <= 1) { far = middle; centre = trial; } else { near = middle; }
    }
    return {centre: centre, distance: far, sphere: sphere};
  }

  let cameraMoved = false;  // by the user, since the last fit

  function fitView(points, keepDirection) {
    cameraMoved = false;
    const towards = keepDirection ? camera.position.clone().sub(controls.target).normalize() : startDirection.clone();
    const fit = fitPoints(points, towards);
    const distance = fixedDistance || fit.distance;
    controls.target.copy(fit.centre);
    camera.position.copy(fit.centre).addScaledVector(towards, distance);
    camera.near = distance / 20;
    camera.far = distance * 60;
    camera.updateProjectionMatrix();
    scene.fog = new THREE.Fog(COLOURS.background, distance * 2, distance * 8);
    controls.update();
    placeSun(fit.sphere, towards);
    render();
  }

  function fitOperation(keepDirection) {
    const roots = visibleOperations().map(operationGroup);
    if (ghostGroup) roots.push(ghostGroup);
    const points = cornersOf(roots);
    fitView(points.length > 0 ? points : boxCorners(sceneBounds()), keepDirection);
  }
  function fitScene(keepDirection) { fitView(boxCorners(sceneBounds()), keepDirection); }

  // ---- The timeline ----------------------------------------------------------------------------

  let current = null;
  const chips = [];

  function visibleOperations() {
    if (current === ALL) return operations.map(function (_, o) { return o; });
    return current === null ? [] : [current];
  }

  function show(position) {
    position = Math.max(ALL, Math.min(operations.length - 1, position));
    if (ghostGroup && (position === ALL || ghostVariables[ghostChoice].operation !== position)) showGhosts(-1);
    current = position;
    operationGroups.forEach(function (group) { if (group) group.visible = false; });
    visibleOperations().forEach(function (o) { operationGroup(o).visible = true; });
    chips.forEach(function (chip, k) { chip.classList.toggle('current', k - 1 === position); });
    const chip = chips[position + 1];
    if (chip && chip.scrollIntoView) chip.scrollIntoView({block: 'nearest', inline: 'nearest'});
    highlight(hovered, false);
    highlight(selected, false);
    hovered = null;
    selected = null;
    describeOperation();
    updateCaption();
    showDetails();
    makeLabels();
    fitOperation(firstDrawMs !== null);
  }

  function marksOf(o) {
    const marks = el('span', {class: 'marks'});
    pairsInto[o].forEach(function (pair) {
      const kind = pair.kind || 'pair';
      const mark = el('span', {class: 'mark ' + kind});
      mark.title = assemblyName(pair.assembly) + ': ' + (pair.kind || 'sequential pair') + ' from ' + operations[pair.producer].name;
      marks.appendChild(mark);
    });
    return marks;
  }

  function buildTimeline() {
    const list = document.getElementById('timeline');
    const all = el('li', {title: 'Every operation at once (A)'}, el('span', {class: 'marks'}), 'All');
    all.addEventListener('click', function () { show(ALL); });
    list.appendChild(all);
    chips.push(all);
    operations.forEach(function (operation, o) {
      const chip = el('li', {title: (o + 1) + '. ' + operation.name}, marksOf(o), (o + 1) + ' ' + operation.name);
      chip.addEventListener('click', function () { show(o); });
      list.appendChild(chip);
      chips.push(chip);
    });
    document.getElementById('prev').addEventListener('click', function () { show(current - 1); });
    document.getElementById('next').addEventListener('click', function () { show(current + 1); });
  }

  // ---- The panel -------------------------------------------------------------------------------

  function totals() {
    const plan = doc.plan;
    const rows = [['robots', doc.robot_model.count + ' \u00d7 ' + doc.robot_model.name],
                  ['operations', String(operations.length)],
                  ['potential transfers', String(doc.sequential_pairs.length)]];
    if (plan) {
      rows.push(['regrasps', String(plan.regrasps)], ['transfers', plan.transfers + ' of ' + plan.potential_transfers],
                ['optimal', plan.optimal ? 'proven' : 'not proven'], ['planner', plan.planner + ', seed ' + plan.seed],
                ['stopped by', plan.stopped_by + ' after ' + fixed(plan.seconds, 2) + ' s']);
    }
    if (hasDomains) rows.push(['configurations', doc.domains.total_values + (doc.domains.complete ? '' : ' (building stopped)')]);
    const grid = el('div', {class: 'totals'});
    rows.forEach(function (row) { grid.appendChild(el('span', {}, row[0])); grid.appendChild(el('span', {class: 'value'}, row[1])); });
    return grid;
  }

  function buildSummary() {
    const summary = document.getElementById('summary');
    summary.appendChild(el('h1', {}, doc.problem.name));
    summary.appendChild(el('div', {class: 'muted'}, hasPlan ? 'plan' : 'problem only: no plan given'));
    summary.appendChild(totals());
  }

  function pairLine(pair, into) {
    const kind = pair.kind ? el('span', {class: pair.kind}, pair.kind) : el('span', {class: 'muted'}, 'sequential pair');
    const what = assemblyName(pair.assembly);
    if (into) {
      const from = operations[pair.producer].name;
      const how = pair.kind === 'transfer' ? ': the robot holding it in ' + from + ' keeps its grasp'
        : pair.kind === 'regrasp' ? ': put down after ' + from + ' and grasped anew' : ' from ' + from;
      return el('li', {}, swatch(assemblyColour(pair.assembly)), kind, ' ' + what + how);
    }
    const to = operations[pair.consumer].name;
    const producer = operations[pair.producer];
    const how = pair.kind === 'transfer'
      ? ' into ' + to + ' by the robot holding ' + assemblyName(producer.inputs[pair.via_input].assembly)
      : pair.kind === 'regrasp' ? ' into ' + to + ': regrasped there' : ' into ' + to;
    return el('li', {}, swatch(assemblyColour(pair.assembly)), kind, ' ' + what + how);
  }

  function inputLine(o, i) {
    const input = operations[o].inputs[i];
    const parts = [swatch(assemblyColour(input.assembly)), assemblyName(input.assembly)];
    if (input.robot) parts.push(el('span', {class: 'muted'}, ' \u2014 ' + doc.parts[input.robot.part].name + ' grasp ' + input.robot.grasp_index));
    if (input.variable) parts.push(el('span', {class: 'muted'}, ' \u2014 domain ' + input.variable.domain_size));
    return el.apply(null, ['li', {}].concat(parts));
  }

  function describeOperation() {
    const section = document.getElementById('operation');
    section.textContent = '';
    if (current === ALL) {
      section.appendChild(el('h2', {}, 'All ' + operations.length + ' operations'));
      section.appendChild(el('div', {class: 'muted'}, hasPlan ? 'Every robot of every operation.' : 'Parts where they lie and at their assembly poses.'));
      return;
    }
    const operation = operations[current];
    section.appendChild(el('h2', {}, (current + 1) + ' of ' + operations.length + ': ' + operation.name + ' (' + operation.kind + ')'));
    section.appendChild(el('div', {}, 'output: ', swatch(assemblyColour(operation.output)), assemblyName(operation.output)));
    section.appendChild(el.apply(null, ['ul', {class: 'inputs'}].concat(operation.inputs.map(function (_, i) { return inputLine(current, i); }))));
    if (pairsInto[current].length > 0) {
      section.appendChild(el('div', {class: 'muted'}, 'Into this operation:'));
      section.appendChild(el.apply(null, ['ul', {class: 'pairs'}].concat(pairsInto[current].map(function (p) { return pairLine(p, true); }))));
    }
    if (pairsOutOf[current].length > 0) {
      section.appendChild(el('div', {class: 'muted'}, 'Out of it:'));
      section.appendChild(el.apply(null, ['ul', {class: 'pairs'}].concat(pairsOutOf[current].map(function (p) { return pairLine(p, false); }))));
    }
  }

  function updateCaption() {
    const caption = document.getElementById('caption');
    caption.textContent = '';
    if (current === ALL) {
      caption.appendChild(el('span', {class: 'title'}, doc.problem.name + ': all operations'));
      return;
    }
    const operation = operations[current];
    caption.appendChild(el('span', {class: 'title'}, doc.problem.name + ' \u2014 ' + operation.name));
    caption.appendChild(document.createTextNode(' (' + (current + 1) + ' of ' + operations.length + ')'));
    operation.inputs.forEach(function (input) {
      caption.appendChild(document.createTextNode('  '));
      caption.appendChild(swatch(assemblyColour(input.assembly)));
      caption.appendChild(document.createTextNode(assemblyName(input.assembly)));
    });
  }

  // ---- Hover and click -------------------------------------------------------------------------

  let hovered = null;   // the owner of what is under the pointer
  let selected = null;  // the owner clicked last

  function robotOf(owner) {
    const input = operations[owner.operation].inputs[owner.input];
    return owner.kind === 'ghost' ? input.variable.ghosts[owner.ghost] : input.robot;
  }

  function robotRows(owner) {
    const o = owner.operation, i = owner.input;
    const robot = robotOf(owner);
    const input = operations[o].inputs[i];
    const rows = [['operation', (o + 1) + '. ' + operations[o].name],
                  ['input', (i + 1) + '. ' + assemblyName(input.assembly)],
                  ['part', doc.parts[robot.part].name],
                  ['grasp index', robot.grasp_index + ' (of ' + doc.parts[robot.part].grasps + ')'],
                  ['base', 'x ' + fixed(robot.base.x, 4) + ' m, y ' + fixed(robot.base.y, 4) + ' m, yaw ' + fixed(robot.base.yaw, 4) + ' rad (' + degrees(robot.base.yaw) + ')'],
                  ['joints (rad)', robot.joints.map(function (q) { return fixed(q, 4); }).join(', ')],
                  ['gripper opening', fixed(robot.gripper_opening * 1000, 1) + ' mm']];
    if (owner.kind === 'ghost') rows.unshift(['ghost', (owner.ghost + 1) + ' of ' + input.variable.ghosts.length + ', value ' + robot.value + ' of ' + input.variable.domain_size]);
    return rows.concat(pairRows(o, i));
  }

  function pairRows(o, i) {
    const rows = [];
    const into = pairInto(o, i);
    if (into && into.kind) rows.push(['came in by', into.kind + ' from ' + operations[into.producer].name]);
    const out = transferOut(o, i);
    if (out) rows.push(['goes on', 'keeps its grasp into ' + operations[out.consumer].name + ' (transfer)']);
    const variable = operations[o].inputs[i].variable;
    if (variable) rows.push(['domain size', variable.domain_size + ': ' + variable.summary]);
    return rows;
  }

  function partRows(owner) {
    const o = owner.operation, i = owner.input;
    const input = operations[o].inputs[i];
    const rows = [['operation', (o + 1) + '. ' + operations[o].name],
                  ['input', (i + 1) + '. ' + assemblyName(input.assembly)],
                  ['grasps', String(doc.parts[owner.part].grasps)]];
    if (input.variable) rows.push(['variable', input.variable.name], ['domain size', input.variable.domain_size + ': ' + input.variable.summary]);
    else if (!hasPlan) rows.push(['domain size', 'not computed']);
    return rows;
  }

  function showDetails() {
    const owner = hovered || selected;
    const body = document.getElementById('details-body');
    body.textContent = '';
    body.classList.toggle('muted', !owner);
    if (!owner) { body.textContent = 'Hover over or click a robot or a part.'; return; }
    if (owner.kind === 'robot' || owner.kind === 'ghost') {
      const name = assemblyName(operations[owner.operation].inputs[owner.input].assembly);
      body.appendChild(el('div', {class: 'title'}, (owner.kind === 'ghost' ? 'Ghost robot for ' : 'Robot holding ') + name));
      body.appendChild(table(robotRows(owner)));
    } else if (owner.kind === 'part') {
      body.appendChild(el('div', {class: 'title'}, 'Part ' + doc.parts[owner.part].name));
      body.appendChild(table(partRows(owner)));
    } else if (owner.kind === 'obstacle') {
      body.appendChild(el('div', {class: 'title'}, 'Obstacle ' + doc.obstacles[owner.obstacle].name));
    }
  }

  const raycaster = new THREE.Raycaster();

  function pickables() {
    const roots = visibleOperations().map(operationGroup);
    if (ghostGroup) roots.push(ghostGroup);
    const meshes = [];
    roots.forEach(function (root) { root.traverse(function (object) { if (object.isMesh && object.userData.owner) meshes.push(object); }); });
    scene.children.forEach(function (object) { if (object.isMesh && object.userData.owner) meshes.push(object); });
    return meshes;
  }

  // What is first under the canvas point (client pixels), or null.
  function ownerAt(clientX, clientY) {
    const rect = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2((clientX - rect.left) / rect.width * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    const hits = raycaster.intersectObjects(pickables(), false);
    return hits.length > 0 ? hits[0].object.userData.owner : null;
  }

  function highlight(owner, on) {
    if (!owner || (owner.kind !== 'robot')) return;
    const group = operationGroup(owner.operation).children.find(function (child) {
      return child.userData.kind === 'robot' && child.userData.input === owner.input;
    });
    const materials = group.userData.materials;
    Object.keys(materials).forEach(function (role) { materials[role].emissive.setHex(on ? COLOURS.highlight : 0); });
  }

  function setHovered(owner) {
    if (owner === hovered) return;
    highlight(hovered, false);
    hovered = owner;
    highlight(selected, true);
    highlight(hovered, true);
    showDetails();
    render();
  }

  let pressedAt = null;
  canvas.addEventListener('pointerdown', function (event) { pressedAt = [event.clientX, event.clientY]; });
  canvas.addEventListener('pointermove', function (event) {
    if (event.buttons === 0) setHovered(ownerAt(event.clientX, event.clientY));
  });
  canvas.addEventListener('pointerleave', function () { setHovered(null); });
  canvas.addEventListener('pointerup', function (event) {
    if (!pressedAt || Math.hypot(event.clientX - pressedAt[0], event.clientY - pressedAt[1]) > 4) return;
    highlight(selected, false);
    selected = ownerAt(event.clientX, event.clientY);
    highlight(selected, true);
    showDetails();
    render();
  });

  // ---- The anytime trace -----------------------------------------------------------------------

  function svg(tag, attributes) {
    const node = document.createElementNS('http://www.w3.org/2000/svg', tag);
    Object.keys(attributes).forEach(function (key) { node.setAttribute(key, attributes[key]); });
    return node;
  }

  function drawTrace() {
    const box = document.getElementById('trace');
    if (!hasPlan || doc.plan.trace.length === 0) {
      box.appendChild(el('div', {class: 'muted'}, hasPlan ? 'The plan records no trace.' : 'No plan, no trace.'));
      return;
    }
    const trace = doc.plan.trace;
    const W = 320, H = 150, left = 34, right = 10, top = 10, bottom = 26;
    const tMax = Math.max(doc.plan.seconds, trace[trace.length - 1].t, 1e-6);
    // Starting at 0 would squeeze a trace whose first plan came late into the right edge.
    const tMin = trace[0].t > 0.5 * tMax ? trace[0].t : 0;
    const rMax = Math.max(1, trace[0].regrasps);
    const x = function (t) { return left + (t - tMin) / Math.max(tMax - tMin, 1e-9) * (W - left - right); };
    const y = function (r) { return top + (1 - r / rMax) * (H - top - bottom); };
    const plot = svg('svg', {viewBox: '0 0 ' + W + ' ' + H, role: 'img'});
    plot.appendChild(svg('line', {class: 'axis', x1: left, y1: y(0), x2: W - right, y2: y(0)}));
    plot.appendChild(svg('line', {class: 'axis', x1: left, y1: top, x2: left, y2: y(0)}));
    let path = 'M' + x(trace[0].t) + ' ' + y(trace[0].regrasps);
    trace.forEach(function (point) { path += ' H' + x(point.t) + ' V' + y(point.regrasps); });
    path += ' H' + x(tMax);
    plot.appendChild(svg('path', {class: 'step', d: path}));
    trace.forEach(function (point) {
      const dot = svg('circle', {class: 'trace-point', cx: x(point.t), cy: y(point.regrasps), r: 3});
      dot.appendChild(svg('title', {})).textContent = fixed(point.t, 3) + ' s: ' + plural(point.regrasps, 'regrasp');
      plot.appendChild(dot);
    });
    const text = function (s, tx, ty, anchor, turned) {
      const node = svg('text', {x: tx, y: ty, 'text-anchor': anchor});
      if (turned) node.setAttribute('transform', 'rotate(-90 ' + tx + ' ' + ty + ')');
      node.textContent = s;
      plot.appendChild(node);
    };
    text('0', left - 4, y(0) + 3, 'end');
    text(String(rMax), left - 4, y(rMax) + 3, 'end');
    text(tMin === 0 ? '0 s' : fixed(tMin, 3) + ' s', left, H - 12, 'start');
    text(fixed(tMax, 3) + ' s', W - right, H - 12, 'end');
    text('time since the planner started', (left + W - right) / 2, H - 2, 'middle');
    text('regrasps', 10, (top + y(0)) / 2, 'middle', true);
    box.appendChild(plot);
  }

  // ---- Keys ------------------------------------------------------------------------------------

  document.addEventListener('keydown', function (event) {
    if (event.target && event.target.tagName === 'SELECT') return;
    const actions = {
      ArrowRight: function () { show(current + 1); }, ArrowDown: function () { show(current + 1); },
      PageDown: function () { show(current + 1); }, n: function () { show(current + 1); },
      ArrowLeft: function () { show(current - 1); }, ArrowUp: function () { show(current - 1); },
      PageUp: function () { show(current - 1); }, p: function () { show(current - 1); },
      Home: function () { show(0); }, End: function () { show(operations.length - 1); },
      a: function () { show(ALL); }, f: function () { fitOperation(true); }, s: function () { fitScene(true); },
      l: toggleLabels, g: nextGhosts,
      Escape: function () { highlight(selected, false); selected = null; showDetails(); render(); },
    };
    const action = actions[event.key.length === 1 ? event.key.toLowerCase() : event.key];
    if (!action) return;
    event.preventDefault();
    action();
  });

  function toggleLabels() {
    labelsOn = !labelsOn;
    document.getElementById('toggle-labels').classList.toggle('on', labelsOn);
    render();
  }

  function nextGhosts() {
    if (ghostVariables.length === 0) return;
    showGhosts(ghostChoice + 1 < ghostVariables.length ? ghostChoice + 1 : -1);
  }

  // ---- For tests and tools ---------------------------------------------------------------------

  // A point of the canvas (client pixels) where the first thing hit is what `matches` accepts.
  function screenPointOf(matches) {
    const rect = canvas.getBoundingClientRect();
    const meshes = pickables().filter(function (mesh) { return matches(mesh.userData.owner); });
    for (let m = 0; m < meshes.length; ++m) {
      const p = new THREE.Box3().setFromObject(meshes[m]).getCenter(new THREE.Vector3()).project(camera);
      if (Math.abs(p.x) > 0.98 || Math.abs(p.y) > 0.98 || p.z > 1) continue;
      const x = rect.left + (p.x + 1) / 2 * rect.width, y = rect.top + (1 - p.y) / 2 * rect.height;
      const owner = ownerAt(x, y);
      if (owner && matches(owner)) return {x: x, y: y};
    }
    return null;
  }

  function countDrawn() {
    const counts = {robots: 0, parts: 0, ghosts: 0};
    const visible = function (object) {
      for (let o = object; o; o = o.parent) { if (!o.visible) return false; }
      return true;
    };
    scene.traverse(function (object) {
      const kind = object.userData.kind;
      if (object.isGroup && visible(object)) {
        if (kind === 'robot') counts.robots++;
        else if (kind === 'part') counts.parts++;
        else if (kind === 'ghost') counts.ghosts++;
      }
    });
    return counts;
  }

  // World poses [x, y, z, qw, qx, qy, qz] of the meshes drawn for a robot of the current operation.
  function drawnRobotPoses(input) {
    const group = operationGroup(current).children.find(function (child) {
      return child.userData.kind === 'robot' && child.userData.input === input;
    });
    scene.updateMatrixWorld(true);
    return group.children.map(function (mesh) {
      const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
      mesh.matrixWorld.decompose(p, q, s);
      return [p.x, p.y, p.z, q.w, q.x, q.y, q.z];
    });
  }

  window.tenonViewer = {
    document: doc,
    current: function () { return current; },
    show: show, next: function () { show(current + 1); }, prev: function () { show(current - 1); },
    showGhosts: showGhosts, ghostVariables: ghostVariables,
    drawn: countDrawn,
    robotPoint: function (input) {
      return screenPointOf(function (owner) { return owner && owner.kind === 'robot' && owner.operation === current && owner.input === input; });
    },
    partPoint: function (input) {
      return screenPointOf(function (owner) { return owner && owner.kind === 'part' && owner.operation === current && owner.input === input; });
    },
    detailsText: function () { return document.getElementById('details-body').textContent; },
    drawnRobotPoses: drawnRobotPoses,
    robotColours: [COLOURS.base, COLOURS.arm],
    firstDrawMs: function () { return firstDrawMs; },
  };

  // ---- Start -----------------------------------------------------------------------------------

  function startPosition() {
    if (params.op === 'all') return ALL;
    if (params.op !== undefined) {
      const named = operations.findIndex(function (operation) { return operation.name === params.op; });
      if (named >= 0) return named;
      console.warn('tenon viewer: no operation named "' + params.op + '"; showing the first');
    }
    return hasPlan ? 0 : ALL;
  }

  resize();
  buildFloor(sceneBounds());
  buildObstacles();
  buildSummary();
  buildTimeline();
  fillGhostChoices();
  drawTrace();
  document.getElementById('toggle-labels').classList.toggle('on', labelsOn);
  document.getElementById('fit-operation').addEventListener('click', function () { fitOperation(true); });
  document.getElementById('fit-scene').addEventListener('click', function () { fitScene(true); });
  document.getElementById('toggle-labels').addEventListener('click', toggleLabels);
  controls.addEventListener('change', render);
  controls.addEventListener('start', function () { cameraMoved = true; });
  // A view the user has not moved is fitted again (headless browsers size their window late).
  window.addEventListener('resize', function () {
    resize();
    if (cameraMoved) render(); else fitOperation(true);
  });
  show(startPosition());
  if (params.ghosts !== undefined) {
    const k = ghostVariables.findIndex(function (choice) {
      return operations[choice.operation].inputs[choice.input].variable.name === params.ghosts;
    });
    if (k >= 0) showGhosts(k);
  }
  document.body.dataset.ready = 'true';
})();
