// motiontree monitor page: the tree coloured by status, this tick's motion, Fig. 8 as it
// happens, the events, and the e-stop. Everything arrives on one WebSocket (/api/stream);
// the run's token comes from the URL fragment and travels as a WebSocket subprotocol and
// an Authorization header, never in a URL the server sees.
(() => {
  'use strict';

  const token = new URLSearchParams(location.hash.slice(1)).get('token') || '';
  const COLOURS = { RUNNING: '#f7dc6f', SUCCESS: '#82e0aa', FAILURE: '#f1948a', IDLE: '#ffffff' };
  const UNKNOWN = '#d5d8dc';
  // the plot's fixed skill colours (motiontree.record.plot), then a spare palette
  const SKILLS = { Align: '#4C72B0', Push: '#DD8452', Shake: '#8172B3', CheckCollision: '#C44E52',
                   Wait: '#937860', Done: '#55A868' };
  const SPARE = ['#DA8BC3', '#8C8C8C', '#CCB974', '#64B5CD', '#2F4B7C', '#A05195'];
  const SERIES = ['#D62728', '#2CA02C', '#1F77B4', '#000000'];

  const $ = (id) => document.getElementById(id);
  const state = {
    view: null, frames: [], shown: -1, follow: true, ended: null, events: [],
    charts: {}, spans: {}, open: {}, skillOrder: [], pageDropped: 0, hubDropped: 0,
    nodeEls: [],
  };
  window.motiontree = state;  // for the test suite and the curious

  function colourOf(skill) {
    if (SKILLS[skill]) return SKILLS[skill];
    const i = state.skillOrder.indexOf(skill);
    return SPARE[(i < 0 ? 0 : i) % SPARE.length];
  }

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  function fmt(v) {
    if (v === null || v === undefined) return '–';
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4).replace(/\.?0+$/, '');
    if (Array.isArray(v)) return '(' + v.map(fmt).join(', ') + ')';
    if (typeof v === 'object') return JSON.stringify(v);
    return String(v);
  }

  function setText(id, text) {  // a DOM write only when it changes something
    const e = $(id);
    if (e.textContent !== text) e.textContent = text;
  }

  function setMessage(text) {
    const m = $('message');
    m.hidden = !text;
    m.textContent = text || '';
  }

  // --- the tree ------------------------------------------------------------------------
  function buildTree(view) {
    const box = $('tree');
    box.textContent = '';
    state.nodeEls = [];
    if (view.svg) {
      const doc = new DOMParser().parseFromString(view.svg, 'image/svg+xml');
      const svg = document.importNode(doc.documentElement, true);
      svg.removeAttribute('width');
      svg.removeAttribute('height');
      box.appendChild(svg);
      view.nodes.forEach((n, i) => {
        const g = svg.getElementById ? svg.getElementById('node-' + i) : null;
        const shape = g ? g.querySelector('path, polygon, ellipse') : null;
        if (g) g.setAttribute('data-path', n.path);
        state.nodeEls.push({ box: g, shape });
      });
      return;
    }
    box.classList.add('outline');
    view.nodes.forEach((n) => {
      const d = el('div', 'node');
      d.setAttribute('data-path', n.path);
      d.style.marginLeft = (n.depth * 16) + 'px';
      n.rows.forEach((r) => {
        const text = r.args ? r.text + ' (' + r.args + ')' : r.text;
        d.appendChild(el(r.role === 'name' ? 'strong' : 'div', r.role === 'name' ? '' : 'sub', text));
      });
      box.appendChild(d);
      state.nodeEls.push({ box: d, shape: null });
    });
  }

  function colourTree(statuses) {
    state.nodeEls.forEach((ne, i) => {
      if (!ne.box) return;
      const s = statuses[i];
      if (ne.status === s) return;  // touch the DOM only where a status changed
      ne.status = s;
      ne.box.setAttribute('data-status', s || 'none');
      const c = s ? (COLOURS[s] || UNKNOWN) : UNKNOWN;
      if (ne.shape) ne.shape.setAttribute('fill', c); else ne.box.style.background = c;
    });
  }

  // --- charts ------------------------------------------------------------------------------
  function chartWidth() {
    return Math.max(320, $('charts').clientWidth - 4);
  }

  function buildCharts(view) {
    const box = $('charts');
    box.textContent = '';
    state.charts = {};
    view.charts.forEach((c) => {
      const wrap = el('div', 'chart');
      wrap.setAttribute('data-chart', c.id);
      wrap.appendChild(el('h3', '', c.title + ' [' + c.unit + ']'));
      const holder = el('div');
      wrap.appendChild(holder);
      const caption = el('div', 'caption');
      wrap.appendChild(caption);
      box.appendChild(wrap);
      const data = [[]].concat(c.series.map(() => []));
      const opts = {
        width: chartWidth(), height: 150,
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        scales: { x: { time: false }, y: { range: (u, lo, hi) => yRange(c, lo, hi) } },
        axes: [{ label: 't [s]', size: 30 }, { size: 50 }],
        series: [{ label: 't [s]', value: (u, v) => fmt(v) }].concat(c.series.map((s, k) => ({
          label: s, stroke: SERIES[k % SERIES.length], width: 1.25, spanGaps: false,
          value: (u, v) => fmt(v),
        }))),
        hooks: { draw: [(u) => drawOverlay(u, c)] },
      };
      const plot = new uPlot(opts, data, holder);
      state.charts[c.id] = { spec: c, plot, data, caption };
    });
  }

  function yRange(c, lo, hi) {
    if (lo === null || hi === null || !isFinite(lo) || !isFinite(hi)) { lo = 0; hi = 1; }
    let top = hi;
    c.limits.forEach((l) => { if (l.value <= 3 * Math.max(Math.abs(hi), 1e-9)) top = Math.max(top, l.value); });
    if (c.id === 'force') lo = Math.min(lo, 0);
    const pad = (top - lo) * 0.08 || 1;
    return [lo - (c.id === 'force' && lo === 0 ? 0 : pad), top + pad];
  }

  function drawOverlay(u, c) {
    const ctx = u.ctx;
    const [ymin, ymax] = [u.scales.y.min, u.scales.y.max];
    ctx.save();
    ctx.setLineDash([6, 4]);
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#C44E52';
    ctx.fillStyle = '#C44E52';
    ctx.font = '11px sans-serif';
    const off = [];
    c.limits.forEach((l) => {
      if (l.value < ymin || l.value > ymax) { off.push(l); return; }
      const y = u.valToPos(l.value, 'y', true);
      ctx.beginPath(); ctx.moveTo(u.bbox.left, y); ctx.lineTo(u.bbox.left + u.bbox.width, y); ctx.stroke();
      ctx.textAlign = 'right';
      ctx.fillText(l.label + ' ' + fmt(l.value) + ' ' + c.unit, u.bbox.left + u.bbox.width - 4, y - 4);
    });
    ctx.setLineDash([]);
    // safety events: a red line each; the tick shown, when not following: a grey one
    state.events.filter((e) => e.safety).forEach((e) => vline(u, e.t_s, '#e53e3e'));
    if (!state.follow && state.shown >= 0) vline(u, state.frames[state.shown].t_s, '#52606d');
    ctx.restore();
    const cap = state.charts[c.id] && state.charts[c.id].caption;
    if (cap) {
      cap.textContent = off.length
        ? 'off scale: ' + off.map((l) => l.label + ' ' + fmt(l.value) + ' ' + c.unit).join(', ')
        : '';
    }
  }

  function vline(u, t, colour) {
    if (t < u.scales.x.min || t > u.scales.x.max) return;
    const x = u.valToPos(t, 'x', true);
    const ctx = u.ctx;
    ctx.strokeStyle = colour;
    ctx.beginPath(); ctx.moveTo(x, u.bbox.top); ctx.lineTo(x, u.bbox.top + u.bbox.height); ctx.stroke();
  }

  // --- the skill timeline --------------------------------------------------------------------
  function trackSkills(f) {
    const now = new Set(f.active);
    f.active.forEach((s) => {
      if (!state.skillOrder.includes(s)) state.skillOrder.push(s);
      if (!state.open[s]) { state.open[s] = [f.t_s, f.t_s]; (state.spans[s] = state.spans[s] || []).push(state.open[s]); }
    });
    Object.keys(state.open).forEach((s) => {
      if (!now.has(s)) { state.open[s][1] = f.t_s; delete state.open[s]; } else state.open[s][1] = f.t_s;
    });
  }

  function drawTimeline() {
    const cv = $('timeline');
    const w = cv.clientWidth || 400;
    const rows = state.skillOrder.length || 1;
    const h = Math.max(40, 14 * rows + 18);
    cv.width = w * devicePixelRatio; cv.height = h * devicePixelRatio;
    cv.style.height = h + 'px';
    const ctx = cv.getContext('2d');
    ctx.scale(devicePixelRatio, devicePixelRatio);
    ctx.clearRect(0, 0, w, h);
    if (!state.frames.length) return;
    // the charts' x range is the data's (uPlot's default for x): the same here, from the
    // frames, not from a chart's scale (which a chart updates only when it redraws)
    const first = state.charts[Object.keys(state.charts)[0]];
    const u = first ? first.plot : null;
    const left = u ? u.bbox.left / devicePixelRatio : 50;
    const width = u ? u.bbox.width / devicePixelRatio : w - 60;
    const t0 = state.frames[0].t_s;
    const t1 = state.frames[state.frames.length - 1].t_s;
    const x = (t) => left + (t1 > t0 ? (t - t0) / (t1 - t0) * width : 0);
    const dt = 1 / ((state.view && state.view.info.tick_hz) || 20);
    ctx.font = '11px sans-serif';
    state.skillOrder.forEach((s, r) => {
      ctx.fillStyle = '#52606d';
      ctx.textAlign = 'right';
      ctx.fillText(s, left - 4, 11 + 14 * r);
      ctx.fillStyle = colourOf(s);
      (state.spans[s] || []).forEach(([a, b]) => {
        const end = Math.min(x(b + dt), left + width);  // a tick lasts until the next one
        ctx.fillRect(x(a), 2 + 14 * r, Math.max(2, end - x(a)), 11);
      });
    });
    state.events.filter((e) => e.safety).forEach((e) => {
      ctx.fillStyle = '#e53e3e';
      ctx.fillRect(x(e.t_s) - 1, 0, 2, h);
    });
    if (!state.follow && state.shown >= 0) {
      ctx.fillStyle = '#52606d';
      ctx.fillRect(x(state.frames[state.shown].t_s), 0, 1, h);
    }
  }

  // --- frames and events -----------------------------------------------------------------
  function addFrame(f) {
    const last = state.frames.length ? state.frames[state.frames.length - 1].i : -1;
    if (f.i > last + 1) state.pageDropped += f.i - last - 1;  // frames this page never got
    state.frames.push(f);
    if (typeof f.hub_dropped === 'number') state.hubDropped = f.hub_dropped;
    Object.values(state.charts).forEach((ch) => {
      ch.data[0].push(f.t_s);
      const vals = f.values[ch.spec.id] || [];
      ch.spec.series.forEach((s, k) => ch.data[k + 1].push(vals[k] === undefined ? null : vals[k]));
    });
    trackSkills(f);
    f.safety_events.forEach((e) => addEvent(Object.assign({ safety: true }, e)));
    f.events.forEach((e) => addEvent(e));
  }

  function addEvent(e) {
    state.events.push(e);
    const li = el('li', e.safety ? 'safety' : (e.kind === 'monitor_command' ? 'monitor' : ''));
    li.textContent = 't = ' + fmt(e.t_s) + ' s  ' + e.kind + (e.cause ? ': ' + e.cause : '')
      + (e.detail && !e.cause ? ' ' + JSON.stringify(e.detail) : '');
    $('events').appendChild(li);
  }

  // a part of the page is rebuilt only when what it shows changed (key: its content)
  function once(id, key, build) {
    const box = $(id);
    if (box.dataset.key === key) return;
    box.dataset.key = key;
    box.textContent = '';
    build(box);
  }

  function show(i) {
    if (i < 0 || i >= state.frames.length) return;
    state.shown = i;
    const f = state.frames[i];
    $('tick').setAttribute('data-shown', String(f.i));  // the tick shown (tests read it)
    setText('tick', String(f.i));
    setText('time', f.t_s.toFixed(3));
    colourTree(f.statuses);
    once('active', f.active.join('|'), (box) => {
      f.active.forEach((s) => { const c = el('span', 'chip', s); c.style.background = colourOf(s); box.appendChild(c); });
      if (!f.active.length) box.appendChild(el('span', 'muted', 'none'));
    });
    const running = state.view.nodes.filter((n, k) => n.kind === 'primitive' && f.statuses[k] === 'RUNNING');
    once('primitives', running.map((n) => n.path).join('|'), (box) => running.forEach((n) => {
      const li = el('li', '', n.name);
      n.rows.filter((r) => r.role === 'fields').forEach((r) => li.appendChild(el('div', 'fields', r.text)));
      box.appendChild(li);
    }));
    setText('conflicts', f.conflicts.length ? f.conflicts.join('; ') : 'none');
    const prev = i > 0 ? state.frames[i - 1].motion_config : null;
    const rows = Object.entries(f.motion_config).map(([k, v]) => [k, fmt(v), prev ? fmt(prev[k]) : fmt(v)]);
    once('config', JSON.stringify(rows), (table) => {
      const body = el('tbody');
      rows.forEach(([k, v, before]) => {
        const tr = el('tr', v !== before ? 'changed' : '');
        tr.appendChild(el('td', '', k));
        tr.appendChild(el('td', '', v));
        body.appendChild(tr);
      });
      table.appendChild(body);
    });
    if (!state.follow) syncSlider();  // following, the slider moves with the charts
  }

  function syncSlider() {
    const slider = $('slider');
    const max = String(Math.max(0, state.frames.length - 1));
    if (slider.max !== max) slider.max = max;
    if (state.shown >= 0 && slider.value !== String(state.shown)) slider.value = String(state.shown);
  }

  // The tick panel and the tree follow at most every TICK_MS, the charts every CHART_MS:
  // an unpaced run sends hundreds of ticks a second, and the browser shares the machine
  // with the run (benchmarks/monitor.py measures its CPU).
  const TICK_MS = 40;
  const CHART_MS = 120;
  function throttled(name, ms, fn) {
    const key = 'timer_' + name;
    if (state[key]) return;
    const last = state['last_' + name] || 0;
    state[key] = setTimeout(() => requestAnimationFrame(() => {
      state[key] = null;
      state['last_' + name] = performance.now();
      fn();
    }), Math.max(0, last + ms - performance.now()));
  }

  function drawCharts() {
    Object.values(state.charts).forEach((ch) => ch.plot.setData(ch.data));
    drawTimeline();
    setText('drops', 'dropped ' + state.pageDropped + ' / ' + state.hubDropped);
    syncSlider();
  }

  function redraw() {
    throttled('tick', TICK_MS, () => {
      if (state.follow) show(state.frames.length - 1);
    });
    throttled('chart', CHART_MS, drawCharts);
  }

  function setState(s, label) {
    document.body.setAttribute('data-state', s);
    $('state').textContent = label || s;
  }

  function handle(msg) {
    if (msg.type === 'hello') {
      state.view = msg;
      const info = msg.info;
      $('what').textContent = [info.task, info.robot, info.variant ? 'variant ' + info.variant : null,
        info.seed !== undefined && info.seed !== null ? 'seed ' + info.seed : null,
        info.mode === 'replay' ? 'replay of ' + info.recording : (info.speed ? info.speed + '× real time' : 'unpaced')]
        .filter(Boolean).join(' · ');
      state.skillOrder = [];  // rows in order of first activation, as the plot's
      buildTree(msg);
      buildCharts(msg);
      msg.history.forEach((h) => handle(h));
      $('estop').disabled = !info.commands;
      $('resume').title = info.commands ? 'resume: ' + info.resume : 'a replay: nothing to command';
      if (info.mode === 'replay') { state.follow = false; setState('ended', 'replay'); }
      else setState('live');
      redraw();
      if (info.mode === 'replay') show(0);
    } else if (msg.type === 'ticks') {
      msg.frames.forEach((f) => addFrame(f));
      redraw();
    } else if (msg.type === 'tick') {
      addFrame(msg);
      redraw();
    } else if (msg.type === 'event') {
      addEvent(msg.event);
    } else if (msg.type === 'end') {
      state.ended = msg;
      drawCharts();  // every tick drawn before the page says the run is over
      if (state.follow) show(state.frames.length - 1);
      $('estop').disabled = true;
      setState(msg.outcome === 'ok' ? 'ended' : 'stopped', 'ended: ' + msg.outcome + ' (' + msg.ended + ')');
      redraw();
    }
    document.body.setAttribute('data-follow', String(state.follow));
  }

  function connect() {
    if (!token) { setMessage('no token in the address (open the URL the run printed: …/#token=…)'); setState('disconnected'); return; }
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const ws = new WebSocket(proto + '//' + location.host + '/api/stream', ['motiontree.v1', 'bearer.' + token]);
    ws.onmessage = (ev) => { try { handle(JSON.parse(ev.data)); } catch (err) { setMessage('bad frame: ' + err); } };
    ws.onclose = () => { if (!state.ended && (!state.view || state.view.info.mode !== 'replay')) setState('disconnected', 'disconnected'); };
    state.ws = ws;
  }

  async function estop() {
    const f = state.frames[state.frames.length - 1];
    const body = { command: 'estop', page_tick: f ? f.i : 0, page_t_s: f ? f.t_s : 0 };
    state.estopPressed = body;
    try {
      const r = await fetch('/api/command', {
        method: 'POST', headers: { 'Content-Type': 'application/json', Authorization: 'Bearer ' + token },
        body: JSON.stringify(body), cache: 'no-store',
      });
      const answer = await r.json();
      state.estopAnswer = answer;
      setMessage(r.ok ? 'e-stop sent: the supervisor holds the robot' : 'e-stop refused: ' + answer.error);
    } catch (err) {
      setMessage('e-stop could not be sent: ' + err + ' (Ctrl-C in the terminal stops the run too)');
    }
  }

  $('estop').addEventListener('click', estop);
  $('slider').addEventListener('input', (ev) => {
    const i = Number(ev.target.value);
    state.follow = i >= state.frames.length - 1 && (!state.view || state.view.info.mode !== 'replay');
    document.body.setAttribute('data-follow', String(state.follow));
    show(i);
    Object.values(state.charts).forEach((ch) => ch.plot.redraw(false));
    drawTimeline();
  });
  $('follow').addEventListener('click', () => {
    state.follow = true;
    document.body.setAttribute('data-follow', 'true');
    redraw();
  });
  window.addEventListener('resize', () => {
    Object.values(state.charts).forEach((ch) => ch.plot.setSize({ width: chartWidth(), height: 150 }));
    drawTimeline();
  });
  connect();
})();
