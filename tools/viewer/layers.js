// Layered playback, shared by both viewer pages (docs/viewer.md, "Layers"): which of the switched-on
// clips drive the same morph target. An engine's mixer blends clips that drive one target by weight
// (three.js and Babylon.js each average them), so a blink over a talking clip that also keys the
// mouth pulls the mouth towards the blink's value: the page lists every such overlap.

// clipTargets: { clip: [target name, ...] } as the engine bound each clip; on: the clip names
// switched on. Returns [{ clips: [a, b], targets: [...] }] for every pair that shares a target, in
// the order of `on`, targets in the order of a's list.
export function overlaps(clipTargets, on) {
  const out = [];
  for (let i = 0; i < on.length; i++)
    for (let j = i + 1; j < on.length; j++) {
      const b = new Set(clipTargets[on[j]] ?? []);
      const shared = (clipTargets[on[i]] ?? []).filter((t) => b.has(t));
      if (shared.length) out.push({ clips: [on[i], on[j]], targets: shared });
    }
  return out;
}

export function overlapText(clipTargets, on) {
  if (on.length < 2) return on.length ? `${on[0]} alone` : 'no clip on';
  const found = overlaps(clipTargets, on);
  if (!found.length) return 'no overlap: each target is driven by one clip';
  return found.map((o) => `${o.clips[0]} and ${o.clips[1]} overlap on ${o.targets.join(', ')}`).join('\n');
}

// One clip's row of the Layers panel, the same on both pages: a checkbox and a weight slider
// (0..1, start 1). `change(on, weight)` runs when the box flips, and when the slider moves while
// the clip is on. Returns the row and its parts (a page may add a tooltip or a readout).
export function layerControls(name, change) {
  const row = document.createElement('div');
  row.className = 'layer';
  row.dataset.layer = name;
  const label = document.createElement('label');
  const check = document.createElement('input');
  check.type = 'checkbox';
  check.setAttribute('aria-label', `${name} on`);
  label.append(check, ` ${name}`);
  const weight = document.createElement('input');
  Object.assign(weight, { type: 'range', min: '0', max: '1', step: '0.01', value: '1' });
  weight.setAttribute('aria-label', `${name} weight`);
  check.addEventListener('change', () => change(check.checked, Number(weight.value)));
  weight.addEventListener('input', () => { if (check.checked) change(true, Number(weight.value)); });
  row.append(label, weight);
  return { row, label, weight };
}
