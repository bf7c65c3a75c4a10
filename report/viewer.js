/* squeal's 3-D viewer (the run report's section, squeal cea's viewer.html): the brake corner's
 * outer surface coloured by the contact pressure on the pads, and each unstable complex mode of a
 * case animated as x(t) = x0 + a Re(phi e^{i w t}) with the amplitude a from the slider (per cent
 * of the model's size for the largest component). Each case's data is its directory's
 * viewer_data.js (squeal.viewer/1, pipeline/viewer.c), loaded on demand by a script element: a
 * page opened as a file may not fetch. three.js r111 (Debian libjs-three), copied beside it.
 *
 * The page's address may say what to show: report.html#viewer&case=NAME&mu=I&mode=K&phase=F&still
 * (mu and mode are indices from 0; phase a fraction of the period; still: no animation; full:
 * the viewer fills the window). The address follows the choices, so a view can be passed on. */
(function () {
    'use strict';
    var cfg = window.squealViewerConfig || {cases: []};
    function el(id) { return document.getElementById(id); }
    function say(t) { el('sqv-status').textContent = t; }
    if (typeof THREE === 'undefined' || typeof THREE.OrbitControls === 'undefined') {
        say('three.js was not found beside the page (viewer/three.min.js, viewer/OrbitControls.js): install Debian ' +
            'libjs-three (or set pipeline.three_js_dir) and run squeal again.');
        console.error('squeal-viewer: three.js missing');
        return;
    }
    if (cfg.cases.length === 0) { say('no case to show'); return; }

    var PART_COLOURS = [0x9aa7b4, 0xb8a58c, 0x8fb39a, 0xb48f9e, 0x9c9cc4, 0xc4b88a, 0x8ab8c4, 0xc49a7a,
                        0xa0c080, 0xb0b0b0, 0x8898b0, 0xc0a0c0];
    var state = {caseIndex: 0, mu: 0, mode: 0, amp: 4, play: true, colour: 'pressure', phase: 0, full: false,
                 hidden: {}};
    var cache = {}, current = null, meshes = [], t0 = performance.now(), still = false;

    (function parseHash() { /* #viewer&case=NAME&mu=I&mode=K&phase=F&still&full */
        var h = window.location.hash, i, kv;
        if (h.indexOf('#viewer') !== 0) return;
        h = h.substring(7).split('&');
        for (i = 0; i < h.length; i++) {
            kv = h[i].split('=');
            if (kv[0] === 'case') {
                for (var c = 0; c < cfg.cases.length; c++)
                    if (cfg.cases[c].name === decodeURIComponent(kv[1])) state.caseIndex = c;
            } else if (kv[0] === 'mu') state.mu = parseInt(kv[1], 10) || 0;
            else if (kv[0] === 'mode') state.mode = parseInt(kv[1], 10) || 0;
            else if (kv[0] === 'phase') state.phase = parseFloat(kv[1]) || 0;
            else if (kv[0] === 'amp') state.amp = parseFloat(kv[1]) || 0;
            else if (kv[0] === 'colour') state.colour = kv[1] === 'motion' ? 'motion' : 'pressure';
            else if (kv[0] === 'still') still = true;
            else if (kv[0] === 'full') state.full = true;
        }
        if (still) state.play = false;
    })();

    var canvas = el('sqv-canvas');
    var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    var camera = new THREE.PerspectiveCamera(35, 1, 0.001, 100);
    var controls = new THREE.OrbitControls(camera, canvas);
    scene.add(new THREE.AmbientLight(0xffffff, 0.45));
    var sun = new THREE.DirectionalLight(0xffffff, 0.65);
    camera.add(sun);
    sun.position.set(0.3, 0.5, 1);
    scene.add(camera);

    function resize() {
        var w = canvas.clientWidth || 800, h = canvas.clientHeight || 560;
        renderer.setSize(w, h, false);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
    }

    /* blue - cyan - green - yellow - red, t in [0, 1] */
    function ramp(t, out, k) {
        var s = [[0.1, 0.2, 0.85], [0.0, 0.75, 0.9], [0.1, 0.8, 0.2], [0.95, 0.85, 0.1], [0.85, 0.1, 0.1]], u, i;
        t = Math.max(0, Math.min(1, t)) * 4;
        i = Math.min(3, Math.floor(t));
        u = t - i;
        out[k] = s[i][0] + u * (s[i + 1][0] - s[i][0]);
        out[k + 1] = s[i][1] + u * (s[i + 1][1] - s[i][1]);
        out[k + 2] = s[i][2] + u * (s[i + 1][2] - s[i][2]);
    }

    function decode(d) {
        var bin = atob(d.data), n = bin.length, u8 = new Uint8Array(n), i, buf;
        for (i = 0; i < n; i++) u8[i] = bin.charCodeAt(i);
        buf = u8.buffer;
        d.parts.forEach(function (p) {
            p.x0 = new Float32Array(buf, p.pos, 3 * p.nv);
            p.cpress = new Float32Array(buf, p.cp, p.nv);
            p.index = new Uint32Array(buf, p.idx, 3 * p.nt);
        });
        d.modes.forEach(function (m) {
            m.q = m.off.map(function (o, k) { return new Int8Array(buf, o, 6 * d.parts[k].nv); });
        });
        d.byMu = d.mu.map(function () { return []; });
        d.modes.forEach(function (m) { d.byMu[m.mu_index].push(m); });
        delete d.data;
        return d;
    }

    function load(name, src, done) {
        if (cache[name]) { done(cache[name]); return; }
        say('loading ' + name + ' ...');
        var s = document.createElement('script');
        window.squealViewerData = null;
        s.src = src;
        s.onload = function () {
            var d = window.squealViewerData;
            window.squealViewerData = null;
            if (!d || d.format !== 'squeal.viewer/1') { say(src + ': not squeal.viewer/1 data'); console.error('squeal-viewer: bad data ' + src); return; }
            cache[name] = decode(d);
            done(cache[name]);
        };
        s.onerror = function () {
            say(src + ' is missing: run the CEA with output.viewer true');
            console.error('squeal-viewer: missing ' + src);
        };
        document.head.appendChild(s);
    }

    function option(sel, value, text) {
        var o = document.createElement('option');
        o.value = value;
        o.textContent = text;
        sel.appendChild(o);
    }

    function currentMode() {
        if (!current) return null;
        var list = current.byMu[state.mu] || [];
        return list[state.mode] || null;
    }

    function fillModes() {
        var sel = el('sqv-mode'), list = current.byMu[state.mu] || [], i;
        sel.innerHTML = '';
        if (list.length === 0) option(sel, 0, 'none unstable');
        for (i = 0; i < list.length; i++)
            option(sel, i, list[i].freq_hz.toFixed(1) + ' Hz, ' + (list[i].real_per_s >= 0 ? '+' : '') +
                   list[i].real_per_s.toFixed(1) + ' 1/s' + (list[i].id ? ' (id ' + list[i].id + ')' : ''));
        if (state.mode >= list.length) state.mode = 0;
        sel.value = state.mode;
    }

    function colour() {
        var m = currentMode(), pmax = current.pmax > 0 ? current.pmax : 1, big = 0;
        if (state.colour === 'motion' && m)
            current.parts.forEach(function (p, k) { if (!state.hidden[p.name]) big = Math.max(big, m.scale[k]); });
        current.parts.forEach(function (p, k) {
            var attr = p.mesh.geometry.attributes.color, c = attr.array, base = new THREE.Color(PART_COLOURS[k % PART_COLOURS.length]);
            var i, q, s, re, im, a;
            for (i = 0; i < p.nv; i++) {
                if (state.colour === 'motion' && m && big > 0) {
                    q = m.q[k];
                    s = m.scale[k] / 127;
                    a = 0;
                    for (var d = 0; d < 3; d++) {
                        re = q[6 * i + d] * s;
                        im = q[6 * i + 3 + d] * s;
                        a += re * re + im * im;
                    }
                    ramp(Math.sqrt(a) / big, c, 3 * i);
                } else if (state.colour === 'pressure' && p.cpress[i] > 0) {
                    ramp(p.cpress[i] / pmax, c, 3 * i);
                } else {
                    c[3 * i] = base.r;
                    c[3 * i + 1] = base.g;
                    c[3 * i + 2] = base.b;
                }
            }
            attr.needsUpdate = true;
        });
        el('sqv-legend').innerHTML = state.colour === 'motion'
            ? (m ? '|&phi;| of the mode: blue 0 &rarr; red its largest on the parts shown' : 'no unstable mode')
            : 'contact pressure: blue 0 &rarr; red ' + (pmax / 1e6).toFixed(3) + ' MPa';
    }

    function pose(theta) {
        var m = currentMode(), size = current.size_m;
        current.parts.forEach(function (p, k) {
            var attr = p.mesh.geometry.attributes.position, a = attr.array, x0 = p.x0, i, d, q, cs, sn;
            if (!m || state.amp <= 0) {
                a.set(x0);
            } else {
                q = m.q[k];
                cs = Math.cos(theta) * m.scale[k] / 127 * state.amp / 100 * size;
                sn = Math.sin(theta) * m.scale[k] / 127 * state.amp / 100 * size;
                for (i = 0; i < p.nv; i++)
                    for (d = 0; d < 3; d++) a[3 * i + d] = x0[3 * i + d] + cs * q[6 * i + d] - sn * q[6 * i + 3 + d];
            }
            attr.needsUpdate = true;
        });
    }

    function info() {
        var m = currentMode(), c = cfg.cases[state.caseIndex].name;
        el('sqv-info').textContent = m
            ? c + ', mu ' + current.mu[state.mu] + ': ' + m.freq_hz.toFixed(1) + ' Hz, real part ' +
              (m.real_per_s >= 0 ? '+' : '') + m.real_per_s.toFixed(2) + ' 1/s, damping ratio ' + m.damping_ratio.toPrecision(3)
            : c + ', mu ' + current.mu[state.mu] + ': no unstable mode (the static contact pressure)';
        if (history.replaceState) {
            var h = '#viewer&case=' + encodeURIComponent(c) + '&mu=' + state.mu + '&mode=' + state.mode;
            if (!state.play) h += '&phase=' + state.phase.toFixed(3) + '&still';
            if (state.full) h += '&full';
            try { history.replaceState(null, '', h); } catch (e) { /* a page opened as a file may refuse */ }
        }
    }

    function render() {
        if (!current) return;
        var theta = 2 * Math.PI * (state.play ? ((performance.now() - t0) / 1500) % 1 : state.phase);
        pose(theta);
        renderer.render(scene, camera);
    }

    function show(d) {
        var parts = el('sqv-parts'), i;
        meshes.forEach(function (m) { scene.remove(m); m.geometry.dispose(); m.material.dispose(); });
        meshes = [];
        current = d;
        parts.innerHTML = 'parts: ';
        d.parts.forEach(function (p, k) {
            var g = new THREE.BufferGeometry(), mat, mesh, lab = document.createElement('label'), cb = document.createElement('input');
            g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(p.x0), 3));
            g.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * p.nv), 3));
            g.setIndex(new THREE.BufferAttribute(p.index, 1));
            g.computeVertexNormals();
            mat = new THREE.MeshPhongMaterial({vertexColors: THREE.VertexColors, side: THREE.DoubleSide, shininess: 15});
            mesh = new THREE.Mesh(g, mat);
            mesh.visible = !state.hidden[p.name];
            p.mesh = mesh;
            scene.add(mesh);
            meshes.push(mesh);
            cb.type = 'checkbox';
            cb.checked = mesh.visible;
            cb.onchange = function () { state.hidden[p.name] = !cb.checked; mesh.visible = cb.checked; colour(); render(); };
            lab.appendChild(cb);
            lab.appendChild(document.createTextNode(' ' + p.name + ' '));
            parts.appendChild(lab);
        });
        var mu = el('sqv-mu');
        mu.innerHTML = '';
        for (i = 0; i < d.mu.length; i++) option(mu, i, d.mu[i] + ' (' + d.byMu[i].length + ' unstable)');
        if (state.mu >= d.mu.length) state.mu = 0;
        mu.value = state.mu;
        fillModes();
        if (!camera.userData.framed) { /* the first case frames the view; later ones keep it */
            camera.position.set(0.45 * d.size_m, -1.15 * d.size_m, 0.5 * d.size_m);
            camera.up.set(0, 0, 1);
            controls.target.set(0, 0, 0);
            camera.near = d.size_m / 100;
            camera.far = d.size_m * 20;
            camera.updateProjectionMatrix();
            controls.update();
            camera.userData.framed = true;
        }
        colour();
        info();
        render();
        say('');
        console.log('squeal-viewer: ready case=' + cfg.cases[state.caseIndex].name + ' mu=' + state.mu + ' mode=' +
                    state.mode + ' modes=' + d.modes.length + ' parts=' + d.parts.length);
    }

    function selectCase(k) {
        state.caseIndex = k;
        load(cfg.cases[k].name, cfg.cases[k].src, show);
    }

    var cs = el('sqv-case');
    cfg.cases.forEach(function (c, k) { option(cs, k, c.name); });
    cs.value = state.caseIndex;
    cs.onchange = function () { state.mode = 0; selectCase(parseInt(cs.value, 10)); };
    el('sqv-mu').onchange = function () { state.mu = parseInt(this.value, 10); state.mode = 0; fillModes(); colour(); info(); render(); };
    el('sqv-mode').onchange = function () { state.mode = parseInt(this.value, 10); colour(); info(); render(); };
    el('sqv-amp').value = state.amp;
    el('sqv-amp').oninput = function () { state.amp = parseFloat(this.value); render(); };
    el('sqv-play').checked = state.play;
    el('sqv-play').onchange = function () {
        if (!this.checked) state.phase = ((performance.now() - t0) / 1500) % 1;
        else t0 = performance.now() - state.phase * 1500;
        state.play = this.checked;
        info();
    };
    el('sqv-colour').value = state.colour;
    el('sqv-colour').onchange = function () { state.colour = this.value; colour(); render(); };
    el('sqv-full').onclick = function () {
        state.full = !state.full;
        el('sqv').className = state.full ? 'sqv full' : 'sqv';
        document.body.style.overflow = state.full ? 'hidden' : '';
        resize();
        info();
        render();
    };
    if (state.full) {
        el('sqv').className = 'sqv full';
        document.body.style.overflow = 'hidden';
    }
    controls.addEventListener('change', function () { if (!state.play) render(); });
    window.addEventListener('resize', function () { resize(); render(); });
    resize();
    (function loop() {
        if (state.play) render();
        requestAnimationFrame(loop);
    })();
    selectCase(state.caseIndex);
})();
