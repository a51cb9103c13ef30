// The library's two sit-stand rules as the controls apply them while a value moves (the service
// checks both again on every request): with split off, sit-to-stand sets stand-to-sit too; with
// split on, the two stay within the separation limit, the moved one held at the limit.

/// The values after `key` is set to `value`: {values, bite}, where `bite` ({moved, other, held})
/// says where the separation rule held the moved value, else null. `keys` = [leader, follower],
/// the table's linked pair (the follower's `linked_to` is the leader: sit_to_stand, stand_to_sit);
/// `separation` the limit in points (null: none published).
export function setSitStandAware(values, key, value, { keys: [sts, sts2], split, separation }) {
  const next = { ...values, [key]: value };
  if (!split) {
    if (key === sts) next[sts2] = value;
    return { values: next, bite: null };
  }
  if ((key !== sts && key !== sts2) || !separation) return { values: next, bite: null };
  const other = key === sts ? sts2 : sts;
  const gap = next[key] - next[other];
  if (Math.abs(gap) <= separation) return { values: next, bite: null };
  const held = next[other] + Math.sign(gap) * separation;
  next[key] = held;
  return { values: next, bite: { moved: key, other, held } };
}
