// hlslc playground: the page's script. No libraries: the editor is a textarea over a highlighted <pre>, and
// everything else comes from the JSON endpoints (/api/compile, /api/fit, /api/render, /api/trade).
'use strict';

const DEFAULT_SOURCE = `// Edit the effect: the listing, the fit table and the render follow.
// Parameters with a semantic are bound by the scene; the others get
// controls from their annotations (UIName, UIWidget, UIMin, UIMax).
float4x4 matWorldViewProj : WORLDVIEWPROJECTION;
float4x4 matWorld : WORLD;
float4 vecEye : VIEWPOSITION;

float4 vecLightDir < string UIName = "Light direction"; >
    = { -0.45, 0.55, 0.70, 0 };
float4 DiffuseColor < string UIName = "Diffuse colour";
                      string UIWidget = "color"; > = { 0.9, 0.25, 0.1, 1 };
float4 AmbientColor < string UIName = "Ambient colour";
                      string UIWidget = "color"; > = { 0.08, 0.04, 0.04, 1 };
float SpecularPower < string UIName = "Shininess"; string UIWidget = "slider";
                      float UIMin = 1; float UIMax = 64; float UIStep = 1; > = 16;

struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float3 Light : TEXCOORD0;
    float3 Norm : TEXCOORD1;
    float3 View : TEXCOORD2;
};

VS_OUTPUT VS(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_OUTPUT Out = (VS_OUTPUT)0;
    Out.Pos = mul(Pos, matWorldViewProj);
    Out.Light = vecLightDir.xyz;
    float3 PosWorld = mul(Pos, matWorld).xyz;
    Out.View = vecEye.xyz - PosWorld;
    Out.Norm = mul(Normal, (float3x3)matWorld);
    return Out;
}

float4 PS(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1,
          float3 View : TEXCOORD2) : COLOR
{
    float3 N = normalize(Norm);
    float3 L = normalize(Light);
    float3 V = normalize(View);
    float diff = saturate(dot(N, L));
    float3 R = normalize(2 * diff * N - L);
    float spec = pow(saturate(dot(R, V)), SpecularPower);
    return AmbientColor + DiffuseColor * diff + spec;
}

technique Phong
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
}
`;

const PROFILES = ['vs_1_1', 'vs_2_0', 'vs_2_a', 'vs_2_x', 'vs_2_sw', 'vs_3_0', 'vs_3_sw', 'ps_1_1', 'ps_1_2', 'ps_1_3',
  'ps_1_4', 'ps_2_0', 'ps_2_a', 'ps_2_b', 'ps_2_x', 'ps_2_sw', 'ps_3_0', 'ps_3_sw', 'fx_2_0'];
const FILE = 'playground.fx';

const $ = (id) => document.getElementById(id);
const ui = {
  source: $('source'), highlight: $('highlight'), gutter: $('gutter'), diagnostics: $('diagnostics'),
  entry: $('entry'), profile: $('profile'), technique: $('technique'), precision: $('precision'), math: $('math'),
  mesh: $('mesh'), status: $('status'), listing: $('listing'), slots: $('slots'), image: $('image'),
  controls: $('controls'), renderInfo: $('render-info'), renderError: $('render-error'), fit: $('fit'),
  trade: $('trade'), tradeRun: $('trade-run'),
};

const state = {
  diagnostics: [], functions: [], techniques: [], controls: [], controlsKey: '',
  values: {},    // parameter name -> numbers (the controls' current values)
  touched: {},   // parameter name -> the user changed it (a new default in the source does not override it)
  seq: { compile: 0, render: 0, fit: 0, trade: 0 },
  times: {},
  compiles: 0, renders: 0,
};

// ---- highlighting ----

const KEYWORDS = new Set(('if else for while do return break continue discard switch case default struct typedef static ' +
  'const uniform extern shared volatile in out inout inline technique pass compile sampler_state true false row_major ' +
  'column_major register packoffset precise nointerpolation linear centroid').split(' '));
const TYPES = new Set(('void bool int uint half float double dword vector matrix string texture texture1D texture2D ' +
  'texture3D textureCUBE sampler sampler1D sampler2D sampler3D samplerCUBE').split(' '));
const INTRINSICS = new Set(('abs acos all any asin atan atan2 ceil clamp clip cos cosh cross ddx ddy degrees determinant ' +
  'distance dot exp exp2 faceforward floor fmod frac frexp fwidth isfinite isinf isnan ldexp length lerp lit log log10 ' +
  'log2 max min modf mul noise normalize pow radians reflect refract round rsqrt saturate sign sin sincos sinh ' +
  'smoothstep sqrt step tan tanh tex1D tex1Dbias tex1Dgrad tex1Dlod tex1Dproj tex2D tex2Dbias tex2Dgrad tex2Dlod ' +
  'tex2Dproj tex3D tex3Dbias tex3Dgrad tex3Dlod tex3Dproj texCUBE texCUBEbias texCUBEgrad texCUBElod texCUBEproj ' +
  'transpose trunc D3DCOLORtoUBYTE4').split(' '));
const VECTOR_TYPE = /^(bool|int|uint|half|float|double)[1-4](x[1-4])?$/;
const CLASSES = ['', 'kw', 'type', 'fn', 'num', 'str', 'com', 'sem', 'pp'];
const C = Object.fromEntries(CLASSES.map((c, i) => [c, i]));

// One class index per character of `text`.
function classify(text) {
  const cls = new Uint8Array(text.length);
  const rules = [
    [/\/\/[^\n]*/y, C.com], [/\/\*[\s\S]*?(\*\/|$)/y, C.com], [/"(?:[^"\\\n]|\\.)*"?/y, C.str],
    [/(?:0[xX][0-9a-fA-F]+|(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)[fFhHlLuU]?/y, C.num],
  ];
  let i = 0, lineStart = true;
  while (i < text.length) {
    const ch = text[i];
    if (ch === '\n') { lineStart = true; i++; continue; }
    if (ch === ' ' || ch === '\t' || ch === '\r') { i++; continue; }
    if (ch === '#' && lineStart) {
      let j = text.indexOf('\n', i);
      if (j < 0) j = text.length;
      cls.fill(C.pp, i, j);
      i = j;
      continue;
    }
    lineStart = false;
    let matched = false;
    for (const [re, c] of rules) {
      re.lastIndex = i;
      const m = re.exec(text);
      if (m && m[0].length) {
        cls.fill(c, i, i + m[0].length);
        i += m[0].length;
        matched = true;
        break;
      }
    }
    if (matched) continue;
    const id = /[A-Za-z_]\w*/y;
    id.lastIndex = i;
    const m = id.exec(text);
    if (m) {
      const w = m[0];
      let k = i - 1;
      while (k >= 0 && (text[k] === ' ' || text[k] === '\t')) k--;
      const afterColon = k >= 0 && text[k] === ':' && text[k - 1] !== ':';
      let c = C[''];
      if (KEYWORDS.has(w)) c = C.kw;
      else if (TYPES.has(w) || VECTOR_TYPE.test(w)) c = C.type;
      else if (afterColon) c = C.sem;
      else if (INTRINSICS.has(w)) c = C.fn;
      cls.fill(c, i, i + w.length);
      i += w.length;
      continue;
    }
    i++;
  }
  return cls;
}

function escapeHtml(s) {
  return s.replace(/[&<>"]/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[ch]);
}

// The highlighted source, one <span class="line"> per line, with diagnostics marked on their lines and columns.
function highlight(text, diags) {
  const cls = classify(text);
  const byLine = new Map();
  for (const d of diags) {
    if (d.file !== FILE || !d.line) continue;
    if (!byLine.has(d.line)) byLine.set(d.line, []);
    byLine.get(d.line).push(d);
  }
  const lines = text.split('\n');
  let offset = 0, html = '';
  lines.forEach((line, index) => {
    const n = index + 1;
    const marks = byLine.get(n) || [];
    const sev = marks.some((d) => d.severity === 'error') ? 'error' : marks.length ? 'warning' : '';
    const mark = new Array(line.length).fill('');
    for (const d of marks) {
      const c0 = Math.max(0, d.col - 1), c1 = d.endCol >= d.col ? d.endCol : Math.max(c0 + 1, line.length);
      for (let c = c0; c < Math.min(c1, line.length); c++) if (mark[c] !== 'error') mark[c] = d.severity;
    }
    let out = '', run = '', runKey = null;
    const flush = () => {
      if (!run) return;
      const [c, m] = runKey.split('|');
      const classes = [c !== '0' ? 'tok-' + CLASSES[+c] : '', m ? 'mark-' + m : ''].filter(Boolean).join(' ');
      out += classes ? `<span class="${classes}">${escapeHtml(run)}</span>` : escapeHtml(run);
      run = '';
    };
    for (let c = 0; c < line.length; c++) {
      const key = cls[offset + c] + '|' + (mark[c] === 'error' || mark[c] === 'warning' ? mark[c] : '');
      if (key !== runKey) { flush(); runKey = key; }
      run += line[c];
    }
    flush();
    html += `<span class="line${sev ? ' ' + sev : ''}" data-line="${n}">${out || ' '}</span>`;
    offset += line.length + 1;
  });
  return { html, count: lines.length, byLine };
}

function renderEditor() {
  const { html, count, byLine } = highlight(ui.source.value, state.diagnostics);
  ui.highlight.innerHTML = html;
  let g = '';
  for (let n = 1; n <= count; n++) {
    const ds = byLine.get(n);
    if (ds) {
      const sev = ds.some((d) => d.severity === 'error') ? 'error' : 'warning';
      const title = ds.map((d) => d.text || `${d.severity} ${d.code}: ${d.message}`).join('\n');
      g += `<div class="ln ${sev}" data-line="${n}" data-code="${escapeHtml(ds.map((d) => d.code).join(' '))}" title="${escapeHtml(title)}">${n}</div>`;
    } else {
      g += `<div class="ln" data-line="${n}">${n}</div>`;
    }
  }
  ui.gutter.innerHTML = g;
}

function renderDiagnostics() {
  ui.diagnostics.innerHTML = '';
  for (const d of state.diagnostics) {
    const li = document.createElement('li');
    li.className = d.severity;
    li.dataset.line = d.line;
    li.dataset.code = d.code;
    li.textContent = d.text || `${d.file}(${d.line},${d.col}): ${d.severity} ${d.code}: ${d.message}`;
    li.addEventListener('click', () => goToLine(d.line, d.col));
    ui.diagnostics.appendChild(li);
  }
}

function goToLine(line, col) {
  const lines = ui.source.value.split('\n');
  let pos = 0;
  for (let i = 0; i < line - 1 && i < lines.length; i++) pos += lines[i].length + 1;
  pos += Math.max(0, (col || 1) - 1);
  ui.source.focus();
  ui.source.setSelectionRange(pos, pos);
}

// ---- requests ----

async function post(path, body) {
  try {
    const r = await fetch(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
    let json = null;
    try { json = await r.json(); } catch (e) { json = { ok: false, error: `${path}: HTTP ${r.status}, not JSON` }; }
    return { status: r.status, json };
  } catch (e) {
    return { status: 0, json: { ok: false, error: `${path}: ${e.message} (is hlslc serve running?)` } };
  }
}

function debounce(fn, ms) {
  let t = null;
  return () => { clearTimeout(t); t = setTimeout(fn, ms); };
}

function showStatus() {
  const parts = [];
  if (state.times.compile !== undefined) parts.push(`compiled in ${state.times.compile.toFixed(1)} ms`);
  if (state.times.render !== undefined) parts.push(`rendered in ${state.times.render.toFixed(0)} ms`);
  if (state.times.fit !== undefined) parts.push(`fit in ${state.times.fit.toFixed(0)} ms`);
  ui.status.textContent = parts.join(' · ');
}

function fillSelect(select, items, keep) {
  const current = select.value;
  select.innerHTML = '';
  for (const it of items) {
    const o = document.createElement('option');
    o.value = it.value; o.textContent = it.label;
    select.appendChild(o);
  }
  if (items.some((it) => it.value === current)) select.value = current;
  else if (keep !== undefined && items.some((it) => it.value === keep)) select.value = keep;
  else if (items.length) select.value = items[0].value;
}

async function compile() {
  const seq = ++state.seq.compile;
  const fx = ui.profile.value === 'fx_2_0';
  const { status, json } = await post('/api/compile', { source: ui.source.value, entry: ui.entry.value || 'main', profile: ui.profile.value });
  if (seq !== state.seq.compile) return;
  state.compiles++;
  if (status !== 200) {
    state.diagnostics = [];
    ui.listing.textContent = json.error || `HTTP ${status}`;
    ui.slots.textContent = '';
  } else {
    state.diagnostics = json.diagnostics || [];
    ui.listing.textContent = json.ok ? json.listing : 'compilation failed; no code produced';
    ui.slots.textContent = json.ok && json.slots ? `${json.slots.total} slots (${json.slots.alu} arithmetic, ${json.slots.tex} texture)` : 'no code';
    ui.slots.dataset.total = json.ok && json.slots ? json.slots.total : '';
    state.times.compile = json.ms;
    if (json.functions && json.functions.length) {
      state.functions = json.functions;
      fillSelect(ui.entry, json.functions.map((f) => ({ value: f, label: f })));
    }
    state.techniques = json.techniques || [];
    const techs = state.techniques.map((t) => ({ value: t, label: t }));
    techs.push({ value: '-', label: '(the entry on a quad)' });
    fillSelect(ui.technique, techs);
    if (json.controls) updateControls(json.controls);
  }
  ui.entry.disabled = fx;
  renderEditor();
  renderDiagnostics();
  showStatus();
}

// ---- controls from annotations ----

function hex(v) { return Math.round(Math.min(1, Math.max(0, v)) * 255).toString(16).padStart(2, '0'); }

function updateControls(controls) {
  const key = JSON.stringify(controls.map((c) => [c.name, c.type, c.widget, c.label, c.min, c.max, c.step]));
  for (const c of controls) {
    if (!state.touched[c.name] || !state.values[c.name] || state.values[c.name].length !== c.components) {
      state.values[c.name] = c.values.slice();
    }
  }
  const rebuild = key !== state.controlsKey;
  state.controls = controls;
  state.controlsKey = key;
  if (rebuild) buildControls();
  else syncControls();
}

function buildControls() {
  ui.controls.innerHTML = '';
  for (const c of state.controls) {
    const label = document.createElement('label');
    label.textContent = c.label;
    label.title = `${c.type} ${c.name}`;
    const box = document.createElement('div');
    box.className = 'values';
    box.dataset.param = c.name;
    const values = state.values[c.name];
    if (c.widget === 'color') {
      const input = document.createElement('input');
      input.type = 'color';
      input.dataset.param = c.name;
      input.value = '#' + hex(values[0]) + hex(values[1]) + hex(values[2]);
      input.addEventListener('input', () => {
        const v = state.values[c.name];
        for (let i = 0; i < 3; i++) v[i] = parseInt(input.value.substr(1 + 2 * i, 2), 16) / 255;
        changed(c.name);
      });
      box.appendChild(input);
    } else {
      for (let i = 0; i < c.components; i++) {
        const input = document.createElement('input');
        input.dataset.param = c.name;
        input.dataset.index = i;
        if (c.widget === 'slider') {
          input.type = 'range';
          input.min = c.min; input.max = c.max;
          input.step = c.step > 0 ? c.step : (c.max - c.min) / 200 || 'any';
        } else {
          input.type = 'number';
          input.step = c.step > 0 ? c.step : 'any';
        }
        input.value = values[i];
        const out = document.createElement('output');
        out.textContent = c.widget === 'slider' ? (+values[i]).toFixed(2) : '';
        input.addEventListener('input', () => {
          const x = parseFloat(input.value);
          if (!Number.isFinite(x)) return;
          state.values[c.name][i] = x;
          out.textContent = c.widget === 'slider' ? x.toFixed(2) : '';
          changed(c.name);
        });
        box.appendChild(input);
        if (c.widget === 'slider') box.appendChild(out);
      }
    }
    ui.controls.appendChild(label);
    ui.controls.appendChild(box);
  }
}

// The source's defaults changed but the controls did not: show the new values.
function syncControls() {
  for (const input of ui.controls.querySelectorAll('input')) {
    const v = state.values[input.dataset.param];
    if (!v || document.activeElement === input) continue;
    if (input.type === 'color') input.value = '#' + hex(v[0]) + hex(v[1]) + hex(v[2]);
    else input.value = v[+input.dataset.index];
  }
}

function changed(name) {
  state.touched[name] = true;
  scheduleRender();
}

// ---- render ----

function renderRequest() {
  const req = {
    source: ui.source.value, width: 256, height: 256, precision: ui.precision.value, math: ui.math.value,
    mesh: ui.mesh.value, params: {},
  };
  for (const c of state.controls) req.params[c.name] = state.values[c.name];
  if (ui.technique.value && ui.technique.value !== '-') {
    req.technique = ui.technique.value;
  } else {
    const p = ui.profile.value;
    if (!p.startsWith('ps_')) return { error: 'no technique: pick a pixel shader profile to render the entry point on a quad' };
    req.ps = { entry: ui.entry.value, profile: p };
    req.mesh = 'quad';
  }
  return req;
}

async function render() {
  const req = renderRequest();
  if (req.error) {
    ui.renderError.textContent = req.error;
    return;
  }
  const seq = ++state.seq.render;
  const { status, json } = await post('/api/render', req);
  if (seq !== state.seq.render) return;
  state.renders++;
  if (status === 200 && json.ok) {
    ui.image.src = json.image;
    ui.renderError.textContent = '';
    const s = json.stats;
    ui.renderInfo.textContent = `${json.width}x${json.height}, ${json.precision}/${json.math}, ${s.pixels} pixels, ${s.instructions} instructions`;
    state.times.render = json.ms;
  } else {
    // The first compiler error says more than "cannot compile".
    const first = (json.diagnostics || '').split('\n').find((l) => l.includes(': error X'));
    ui.renderError.textContent = (json.error || `HTTP ${status}`) + (first ? '\n' + first : '');
  }
  showStatus();
}

// ---- fit ----

function limit(v) { return v < 0 ? '∞' : v; }

function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
}

async function fit() {
  const seq = ++state.seq.fit;
  const p = ui.profile.value;
  const req = { source: ui.source.value };  // fx_2_0: every shader of the effect
  if (p !== 'fx_2_0' && ui.entry.value) req.entry = ui.entry.value;
  if (p.startsWith('vs_')) req.stage = 'vs';
  if (p.startsWith('ps_')) req.stage = 'ps';
  const { status, json } = await post('/api/fit', req);
  if (seq !== state.seq.fit) return;
  ui.fit.innerHTML = '';
  if (status !== 200 || !json.ok) {
    ui.fit.textContent = json.error || `HTTP ${status}`;
    return;
  }
  state.times.fit = json.ms;
  for (const e of json.entries) {
    const title = document.createElement('div');
    title.className = 'fit-title';
    title.textContent = `${e.shader}${e.shader === e.entry ? '' : ': ' + e.entry} (lowest: ${e.lowest || 'none'})`;
    ui.fit.appendChild(title);
    const table = document.createElement('table');
    const head = document.createElement('tr');
    for (const h of ['profile', 'fits', 'slots', 'arithmetic', 'texture', 'temps', 'constants', 'first reason']) {
      const th = document.createElement('th');
      th.textContent = h;
      head.appendChild(th);
    }
    table.appendChild(head);
    for (const r of e.profiles) {
      const tr = document.createElement('tr');
      const u = (v) => (v === null ? '-' : v);
      cell(tr, r.profile);
      cell(tr, !r.supported ? 'n/a' : r.fits ? 'yes' : 'no', r.fits ? 'yes' : 'no');
      cell(tr, `${u(r.slots)}/${limit(r.slotLimit)}`);
      cell(tr, r.arithmeticLimit > 0 ? `${u(r.arithmetic)}/${r.arithmeticLimit}` : '');
      cell(tr, r.textureLimit > 0 ? `${u(r.texture)}/${r.textureLimit}` : '');
      cell(tr, `${u(r.temps)}/${r.tempLimit}`);
      cell(tr, `${u(r.constants)}/${r.constantLimit}`);
      cell(tr, (r.reason || '') + (r.errors > 1 ? ` (+${r.errors - 1} more)` : ''), 'reason');
      table.appendChild(tr);
    }
    ui.fit.appendChild(table);
  }
  showStatus();
}

// ---- trade ----

async function trade() {
  const req = renderRequest();
  if (req.error) {
    ui.trade.textContent = req.error;
    return;
  }
  delete req.precision;
  delete req.math;
  req.width = req.height = 128;
  const seq = ++state.seq.trade;
  ui.trade.textContent = 'running...';
  const { status, json } = await post('/api/trade', req);
  if (seq !== state.seq.trade) return;
  ui.trade.innerHTML = '';
  if (status !== 200 || !json.ok) {
    const div = document.createElement('div');
    div.className = 'error-text';
    div.textContent = json.error || `HTTP ${status}`;
    ui.trade.appendChild(div);
    return;
  }
  if (json.svg) {
    const img = document.createElement('img');
    img.alt = 'the trade plot';
    img.src = 'data:image/svg+xml;charset=utf-8,' + encodeURIComponent(json.svg);
    ui.trade.appendChild(img);
  }
  const rows = json.rows || [];
  if (json.table) {
    const pre = document.createElement('pre');
    pre.className = 'listing';
    pre.textContent = json.table;
    ui.trade.appendChild(pre);
  } else if (rows.length) {
    const keys = Object.keys(rows[0]).filter((k) => typeof rows[0][k] !== 'object');
    const table = document.createElement('table');
    const head = document.createElement('tr');
    for (const k of keys) {
      const th = document.createElement('th');
      th.textContent = k;
      head.appendChild(th);
    }
    table.appendChild(head);
    for (const r of rows) {
      const tr = document.createElement('tr');
      for (const k of keys) cell(tr, r[k] === null || r[k] === undefined ? '' : String(r[k]));
      table.appendChild(tr);
    }
    ui.trade.appendChild(table);
  }
}

// ---- wiring ----

const scheduleCompile = debounce(async () => { await compile(); render(); }, 200);
const scheduleRender = debounce(render, 60);
const scheduleFit = debounce(fit, 600);

function onEdit() {
  renderEditor();
  scheduleCompile();
  scheduleFit();
}

function init() {
  fillSelect(ui.profile, PROFILES.map((p) => ({ value: p, label: p })), 'ps_2_0');
  fillSelect(ui.entry, [{ value: 'PS', label: 'PS' }]);
  ui.source.value = DEFAULT_SOURCE;
  ui.source.addEventListener('input', onEdit);
  ui.source.addEventListener('keydown', (e) => {
    if (e.key === 'Tab' && !e.shiftKey && !e.ctrlKey && !e.metaKey) {
      e.preventDefault();
      const s = ui.source.selectionStart;
      ui.source.setRangeText('    ', s, ui.source.selectionEnd, 'end');
      onEdit();
    }
  });
  for (const sel of [ui.entry, ui.profile]) sel.addEventListener('change', () => { compile(); fit(); render(); });
  for (const sel of [ui.technique, ui.precision, ui.math, ui.mesh]) sel.addEventListener('change', render);
  ui.tradeRun.addEventListener('click', trade);
  renderEditor();
  compile().then(render);
  fit();
}

window.playground = { state, compile, render, fit, trade };
init();
