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
