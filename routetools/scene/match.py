"""Does what is seen now match a memorised scene? Pseudo-physical relations, explained.

:func:`match_scene` is pure and small-n fast (no pandas; O(m * n) for the assignment and
O(m^2) for the pairwise relations, m memorised and n observed landmarks). The verdict:

1. **Presence.** A memorised landmark can correspond to an observed one when they share
   object ids (a landmark of objects ``{1, 3}`` and one of ``{3}`` share one: similarity
   = Dice coefficient of the id multisets, 2|A & B| / (|A| + |B|)); goal landmarks
   (resource, base) correspond by kind, whatever their ids. Ids need not be unique, so the
   assignment is chosen: the best order-preserving one (a dynamic programme over the
   left-to-right order) and the best unconstrained one (greedy by similarity) are both
   scored; the one explaining more memorised landmarks (similarity sum) wins, on a tie
   the better verdict. The reference landmark is assigned first whenever
   any candidate exists.
2. **Reference.** No reference landmark found -> not matched.
3. **Left-of / right-of.** For every pair of matched landmarks, the memorised order must
   hold in the observation; pairs whose bearings differ less than ``order_tolerance_deg``
   (in either view) cannot fail. More than ``max_order_violations`` failures -> not matched.
4. **Nearer / farther** on the distance scale: a pair fails when one view has the first
   landmark in a nearer category and the other view in a farther one.
5. **Categories.** Each matched landmark's direction and distance categories are compared
   (1 - (direction steps + distance steps) / 4, at least 0).
6. **Compass.** Readings farther apart than ``compass_tolerance_deg`` -> not matched; an
   unknown reading (``None`` or NaN, either side) is not checked and the reasons say so.

The score is the weighted mean of the terms presence (similarity sum / m), clutter (matched
/ (matched + unrelated observed)), order and nearer/farther (fraction of pairs held),
categories (mean), and compass (1 - difference / 180, left out when unknown); a scene
matched against itself scores exactly 1. It matches when the reference is found, the
compass and order rules pass and the score reaches ``match_threshold``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from routetools.model import Edge, Landmark, ObjectKind, Scene, wrap_dir_deg
from routetools.scene.config import SceneConfig
from routetools.scene.observe import id_key, landmark_bearing, landmark_kind, landmark_label

_REFERENCE_BONUS = 1000.0
_GEOMETRY_TIEBREAK = 0.1


@dataclass(frozen=True, slots=True)
class MatchResult:
    """The verdict of :func:`match_scene`.

    Attributes:
        matched: whether the observation is the memorised scene.
        score: in [0, 1]; a scene matched against itself scores 1.0.
        correspondence: ``(memorised index, observed index or None)`` for every memorised
            landmark, in memorised order.
        reference_index: index in the OBSERVED landmarks of the memorised reference
            landmark, ``None`` if it was not found.
        reasons: human-readable sentences: which relation held, which failed, the verdict.
        terms: the score terms ``(name, value)`` that entered the weighted mean.
    """

    matched: bool
    score: float
    correspondence: tuple[tuple[int, int | None], ...]
    reference_index: int | None
    reasons: tuple[str, ...]
    terms: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True, slots=True)
class _Place:
    """Where a landmark is seen: bearing, distance and their category indices."""

    dir_deg: float
    dist_cells: float
    dir_index: int
    dist_index: int


@dataclass(frozen=True, slots=True)
class _View:
    landmark: Landmark
    kind: ObjectKind
    ids: dict[str, int]
    size: int
    place: _Place | None  # None for a landmark without geometry

    @property
    def label(self) -> str:
        return landmark_label(self.landmark)


def _place(where: Edge, config: SceneConfig) -> _Place:
    return _Place(
        where.dir_deg,
        where.dist_cells,
        config.direction_index(where.dir_deg),
        config.distance_index(where.dist_cells),
    )


def _view(landmark: Landmark, config: SceneConfig) -> _View:
    objects = landmark.objects
    if len(objects) == 1:  # the common case, without the general bookkeeping
        only = objects[0]
        center = only.center
        if center is None:
            return _View(landmark, only.kind, {id_key(only.id): 1}, 1, None)
        return _View(landmark, only.kind, {id_key(only.id): 1}, 1, _place(center, config))
    where = landmark_bearing(landmark)
    ids: dict[str, int] = {}
    for obj in landmark.objects:
        key = id_key(obj.id)
        ids[key] = ids.get(key, 0) + 1
    return _View(
        landmark=landmark,
        kind=landmark_kind(landmark),
        ids=ids,
        size=len(landmark.objects),
        place=None if where is None else _place(where, config),
    )


def landmark_similarity(memorised: _View, observed: _View) -> float:
    """Similarity in [0, 1] of two landmarks by identity (0 = they cannot correspond)."""
    if memorised.kind is not ObjectKind.LANDMARK or observed.kind is not ObjectKind.LANDMARK:
        return 1.0 if memorised.kind is observed.kind else 0.0
    small, large = (
        (memorised.ids, observed.ids)
        if len(memorised.ids) <= len(observed.ids)
        else (observed.ids, memorised.ids)
    )
    common = 0
    for key, count in small.items():
        other = large.get(key)
        if other:
            common += min(count, other)
    if common == 0:
        return 0.0
    return 2.0 * common / (memorised.size + observed.size)


def _similarities(mem: list[_View], obs: list[_View]) -> list[list[float]]:
    """The m x n similarity matrix, computing only pairs that share an id or a goal kind."""
    by_key: dict[str, set[int]] = {}
    by_kind: dict[ObjectKind, list[int]] = {}
    for j, view in enumerate(obs):
        if view.kind is ObjectKind.LANDMARK:
            for key in view.ids:
                by_key.setdefault(key, set()).add(j)
        else:
            by_kind.setdefault(view.kind, []).append(j)
    out = []
    for view in mem:
        row = [0.0] * len(obs)
        if view.kind is ObjectKind.LANDMARK:
            candidates: set[int] = set()
            for key in view.ids:
                candidates |= by_key.get(key, set())
            for j in candidates:
                row[j] = landmark_similarity(view, obs[j])
        else:
            for j in by_kind.get(view.kind, ()):
                row[j] = 1.0
        out.append(row)
    return out


def _is_unknown(value: float | None) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def _direction_steps(a: int, b: int) -> int:
    # Direction indices -4..4 lie on a circle of 8 steps (behind = -4 = 4).
    diff = abs(a - b) % 8
    return min(diff, 8 - diff)


def _assign_ordered(weights: list[list[float | None]]) -> list[int | None]:
    """Best order-preserving partial assignment (maximum total weight), by DP."""
    m = len(weights)
    n = len(weights[0]) if m else 0
    best = [[0.0] * (n + 1) for _ in range(m + 1)]
    for i in range(m - 1, -1, -1):
        row, below = best[i], best[i + 1]
        w_row = weights[i]
        for j in range(n - 1, -1, -1):
            value = max(below[j], row[j + 1])
            w = w_row[j]
            if w is not None:
                value = max(value, w + below[j + 1])
            row[j] = value
    out: list[int | None] = [None] * m
    i = j = 0
    while i < m and j < n:
        w = weights[i][j]
        if w is not None and best[i][j] == w + best[i + 1][j + 1]:
            out[i] = j
            i += 1
            j += 1
        elif best[i][j] == best[i + 1][j]:
            i += 1
        else:
            j += 1
    return out


def _assign_greedy(weights: list[list[float | None]]) -> list[int | None]:
    """Greedy unconstrained assignment: heaviest compatible pairs first."""
    pairs = sorted(
        ((w, i, j) for i, row in enumerate(weights) for j, w in enumerate(row) if w is not None),
        key=lambda p: (-p[0], p[1], p[2]),
    )
    out: list[int | None] = [None] * len(weights)
    used: set[int] = set()
    for _, i, j in pairs:
        if out[i] is None and j not in used:
            out[i] = j
            used.add(j)
    return out


def match_scene(
    memorised: Scene,
    observed: Sequence[Landmark],
    compass_deg: float | None,
    config: SceneConfig,
    explain: bool = True,
) -> MatchResult:
    """Compare a memorised scene with the landmarks seen now (see the module docstring).

    Args:
        memorised: the scene of the route (its reference landmark has a ``bypass``).
        observed: the landmarks seen now, left to right (e.g. from ``group_landmarks``).
        compass_deg: the compass reading now; ``None`` or NaN when unknown.
        config: scales, tolerance, threshold and weights.
        explain: build the per-relation reasons (the verdict sentence is always given).
    """
    mem = [_view(lm, config) for lm in memorised.landmarks]
    obs = [_view(lm, config) for lm in observed]
    ref = next((i for i, lm in enumerate(memorised.landmarks) if lm.bypass is not None), None)

    similarity = _similarities(mem, obs)
    weights: list[list[float | None]] = []
    for i, a in enumerate(mem):
        row: list[float | None] = []
        for j, b in enumerate(obs):
            s = similarity[i][j]
            if s <= 0:
                row.append(None)
                continue
            if a.place is not None and b.place is not None:
                geo = 1.0 - abs(wrap_dir_deg(a.place.dir_deg - b.place.dir_deg)) / 180.0
            else:
                geo = 0.5
            row.append(s * (1.0 + _GEOMETRY_TIEBREAK * geo) + (_REFERENCE_BONUS if i == ref else 0))
        weights.append(row)

    candidates: list[list[int | None]] = (
        [_assign_ordered(weights)] if mem and obs else [[None] * len(mem)]
    )
    if mem and obs:
        greedy = _assign_greedy(weights)
        if greedy != candidates[0]:
            candidates.append(greedy)
    # The assignment that explains more memorised landmarks wins (so a left-right swap is
    # reported as a swap, not hidden by leaving a landmark out); on a tie, the better verdict.
    best: MatchResult | None = None
    best_key: tuple[float, bool, float] | None = None
    for assignment in candidates:
        result = _evaluate(
            memorised, mem, obs, ref, assignment, similarity, compass_deg, config, explain
        )
        explained = sum(similarity[i][j] for i, j in enumerate(assignment) if j is not None)
        key = (round(explained, 9), result.matched, result.score)
        if best_key is None or key > best_key:
            best, best_key = result, key
    assert best is not None
    return best


@dataclass(slots=True)
class _Why:
    """What a match says of itself: the failures that reject it, and its reasons (the
    per-relation details only when ``explaining``; the verdict and the failures always)."""

    explaining: bool
    reasons: list[str] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)


def _evaluate(
    memorised: Scene,
    mem: list[_View],
    obs: list[_View],
    ref: int | None,
    assignment: list[int | None],
    similarity: list[list[float]],
    compass_deg: float | None,
    config: SceneConfig,
    explain: bool,
) -> MatchResult:
    why = _Why(explain)
    matched_pairs = [(i, j) for i, j in enumerate(assignment) if j is not None]
    reference_index = assignment[ref] if ref is not None else None
    presence, clutter = _presence(mem, obs, ref, assignment, similarity, matched_pairs, why)
    order, relations = _relations(mem, obs, matched_pairs, config, why)
    categories = _categories(mem, obs, matched_pairs, config, why)
    terms: list[tuple[str, float, float]] = [
        ("presence", presence, config.weight_presence),
        ("clutter", clutter, config.weight_clutter),
        ("order", order, config.weight_order),
        ("relations", relations, config.weight_relations),
        ("categories", categories, config.weight_categories),
    ]
    compass = _compass(compass_deg, memorised.compass_deg, config, why)
    if compass is not None:
        terms.append(("compass", compass, config.weight_compass))

    total_weight = sum(w for _, _, w in terms if w > 0)
    score = sum(v * w for _, v, w in terms) / total_weight if total_weight > 0 else 0.0
    score = min(1.0, max(0.0, score))
    if score < config.match_threshold:
        why.failures.append(f"score {score:.2f} below threshold {config.match_threshold:g}")
    matched = not why.failures
    if matched:
        why.reasons.append(f"matched: score {score:.2f} >= threshold {config.match_threshold:g}")
    else:
        why.reasons.append(f"not matched: {'; '.join(why.failures)}")
    return MatchResult(
        matched=matched,
        score=score,
        correspondence=tuple(enumerate(assignment)),
        reference_index=reference_index,
        reasons=tuple(why.reasons),
        terms=tuple((name, value) for name, value, _ in terms),
    )


def _presence(
    mem: list[_View],
    obs: list[_View],
    ref: int | None,
    assignment: list[int | None],
    similarity: list[list[float]],
    matched_pairs: list[tuple[int, int]],
    why: _Why,
) -> tuple[float, float]:
    """Presence (the memorised landmarks found, by similarity) and clutter (the share of
    what is seen that the scene holds); the reference landmark must be found."""
    if ref is None:
        why.failures.append("the memorised scene has no reference landmark")
    elif assignment[ref] is None:
        why.failures.append(f"reference landmark {mem[ref].label} not found")
    if why.explaining:
        for i, j in enumerate(assignment):
            what = "reference landmark" if i == ref else "landmark"
            if j is None:
                if i != ref:
                    why.reasons.append(f"{what} {mem[i].label} not seen")
            else:
                partial = "" if similarity[i][j] >= 1.0 else f" (similarity {similarity[i][j]:.2f})"
                why.reasons.append(f"{what} {mem[i].label} found as observed #{j}{partial}")
        used = {j for _, j in matched_pairs}
        for j, view in enumerate(obs):
            if j not in used:
                why.reasons.append(f"observed #{j} {view.label} is not in the memorised scene")
    m = len(mem)
    presence = sum(similarity[i][j] for i, j in matched_pairs) / m if m else 0.0
    extra = len(obs) - len(matched_pairs)
    clutter = len(matched_pairs) / (len(matched_pairs) + extra) if matched_pairs else 0.0
    return presence, clutter


def _relations(
    mem: list[_View],
    obs: list[_View],
    matched_pairs: list[tuple[int, int]],
    config: SceneConfig,
    why: _Why,
) -> tuple[float, float]:
    """Pairwise relations of the matched landmarks: left-of / right-of (the order) and
    nearer / farther; each the share of pairs that held (1 when there is no pair)."""
    order_pairs = order_held = 0
    rel_pairs = rel_held = 0
    tol = config.order_tolerance_deg
    for x in range(len(matched_pairs)):
        i, j = matched_pairs[x]
        for y in range(x + 1, len(matched_pairs)):
            k, h = matched_pairs[y]
            a_i, a_k, o_j, o_h = mem[i], mem[k], obs[j], obs[h]
            p_i, p_k, q_j, q_h = a_i.place, a_k.place, o_j.place, o_h.place
            if p_i is None or p_k is None or q_j is None or q_h is None:
                continue
            mem_diff = wrap_dir_deg(p_k.dir_deg - p_i.dir_deg)
            obs_diff = wrap_dir_deg(q_h.dir_deg - q_j.dir_deg)
            order_pairs += 1
            ok = (mem_diff >= 0) == (obs_diff >= 0) or abs(mem_diff) < tol or abs(obs_diff) < tol
            mem_side = "left" if mem_diff >= 0 else "right"
            if ok:
                order_held += 1
                if why.explaining:
                    why.reasons.append(f"order {a_i.label} {mem_side} of {a_k.label} held")
            else:
                obs_side = "left" if obs_diff >= 0 else "right"
                why.reasons.append(
                    f"order {a_i.label} {mem_side} of {a_k.label} failed: observed #{j} is "
                    f"{obs_side} of #{h} (swapped left-right)"
                )
            rel_pairs += 1
            mem_rel = _sign(p_i.dist_index - p_k.dist_index)
            obs_rel = _sign(q_j.dist_index - q_h.dist_index)
            if mem_rel * obs_rel >= 0:
                rel_held += 1
            elif why.explaining:
                word = "nearer" if mem_rel < 0 else "farther"
                why.reasons.append(
                    f"nearer/farther failed: memorised {a_i.label} {word} than {a_k.label}, "
                    f"observed the other way round"
                )
    order_violations = order_pairs - order_held
    if order_violations > config.max_order_violations:
        why.failures.append(
            f"{order_violations} left-right order violation{'s' if order_violations != 1 else ''}"
            f" (at most {config.max_order_violations} allowed)"
        )
    if why.explaining and rel_pairs:
        why.reasons.append(f"nearer/farther: {rel_held} of {rel_pairs} pairs held")
    order = order_held / order_pairs if order_pairs else 1.0
    relations = rel_held / rel_pairs if rel_pairs else 1.0
    return order, relations


def _categories(
    mem: list[_View],
    obs: list[_View],
    matched_pairs: list[tuple[int, int]],
    config: SceneConfig,
    why: _Why,
) -> float:
    """How far each matched landmark moved on the direction and distance scales (0 steps:
    1, 4 or more: 0), averaged."""
    steps: list[float] = []
    for i, j in matched_pairs:
        a, b = mem[i].place, obs[j].place
        if a is None or b is None:
            steps.append(1.0 if a is None and b is None else 0.5)
            continue
        moved = _direction_steps(a.dir_index, b.dir_index) + abs(a.dist_index - b.dist_index)
        steps.append(max(0.0, 1.0 - moved / 4.0))
        if why.explaining and moved:
            why.reasons.append(
                f"landmark {mem[i].label}: memorised {config.direction_category(a.dir_deg)}, "
                f"{config.distance_category(a.dist_cells)}; observed "
                f"{config.direction_category(b.dir_deg)}, {config.distance_category(b.dist_cells)}"
            )
    return sum(steps) / len(steps) if steps else 0.0


def _compass(
    now: float | None,
    then: float | None,
    config: SceneConfig,
    why: _Why,
) -> float | None:
    """The compass term (``None`` when either reading is unknown: not checked); a reading
    beyond the tolerance fails the match."""
    if now is None or then is None or _is_unknown(now) or _is_unknown(then):
        side = "observed" if _is_unknown(now) else "memorised"
        why.reasons.append(f"compass unknown ({side} reading missing), not checked")
        return None
    diff = abs(wrap_dir_deg(now - then))
    within = diff <= config.compass_tolerance_deg
    text = (
        f"compass {now:.1f} vs {then:.1f} "
        f"{'within' if within else 'beyond'} tolerance {config.compass_tolerance_deg:g}"
    )
    if within:
        if why.explaining:
            why.reasons.append(text)
    else:
        why.failures.append(text)
    return 1.0 - diff / 180.0


def _sign(value: int) -> int:
    return (value > 0) - (value < 0)
