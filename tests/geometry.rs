//! Geometry queries against independent truths: a brute-force convex-search oracle written here
//! from scratch, parry3d-f64 as a second implementation, and hand-derived configurations.

use corobot_safety::geometry::{
    capsule_distance, point_segment_closest, segment_closest_points, unit_perpendicular, Capsule,
    CapsuleContact, Segment, Vec3, TOLERANCE,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Number of random capsule pairs checked against the oracle and parry.
const PAIR_COUNT: usize = 10_010;
/// Agreement required with the oracle and parry (m).
const DISTANCE_TOLERANCE: f64 = 1e-9;

// ---------------------------------------------------------------------------------------------
// Independent oracle: plain arrays, no code shared with the implementation.
// ---------------------------------------------------------------------------------------------

type P3 = [f64; 3];

fn p3(v: &Vec3) -> P3 {
    [v.x, v.y, v.z]
}

fn sub(u: P3, v: P3) -> P3 {
    [u[0] - v[0], u[1] - v[1], u[2] - v[2]]
}

fn dot(u: P3, v: P3) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

fn lerp(a: P3, b: P3, s: f64) -> P3 {
    [
        a[0] + (b[0] - a[0]) * s,
        a[1] + (b[1] - a[1]) * s,
        a[2] + (b[2] - a[2]) * s,
    ]
}

fn norm(u: P3) -> f64 {
    dot(u, u).sqrt()
}

/// Exact distance from `x` to segment `[a, b]` (orthogonal projection, clamped).
fn oracle_point_segment(x: P3, a: P3, b: P3) -> f64 {
    let d = sub(b, a);
    let len_sq = dot(d, d);
    let t = if len_sq == 0.0 {
        0.0
    } else {
        (dot(sub(x, a), d) / len_sq).clamp(0.0, 1.0)
    };
    norm(sub(x, lerp(a, b, t)))
}

/// Segment-segment distance: f(s) = dist(P(s), segment 2) is convex in s, so a golden-section
/// search over s in [0, 1] to a bracket of 1e-13 finds its minimum.
fn oracle_segment_distance(a1: P3, b1: P3, a2: P3, b2: P3) -> f64 {
    let f = |s: f64| oracle_point_segment(lerp(a1, b1, s), a2, b2);
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut x1 = hi - inv_phi * (hi - lo);
    let mut x2 = lo + inv_phi * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    let mut best = f(0.0).min(f(1.0)).min(f1).min(f2);
    while hi - lo > 1e-13 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - inv_phi * (hi - lo);
            f1 = f(x1);
            best = best.min(f1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + inv_phi * (hi - lo);
            f2 = f(x2);
            best = best.min(f2);
        }
    }
    best.min(f(0.5 * (lo + hi)))
}

fn oracle_axis_distance(c1: &Capsule, c2: &Capsule) -> f64 {
    oracle_segment_distance(
        p3(&c1.segment.a),
        p3(&c1.segment.b),
        p3(&c2.segment.a),
        p3(&c2.segment.b),
    )
}

// ---------------------------------------------------------------------------------------------
// Random families of capsule pairs.
// ---------------------------------------------------------------------------------------------

/// One generated test pair and the family it comes from.
struct Case {
    family: &'static str,
    c1: Capsule,
    c2: Capsule,
    /// Surface distance known by construction, if any (m).
    exact_distance: Option<f64>,
}

fn random_point(rng: &mut StdRng, half_width: f64) -> Vec3 {
    Vec3::new(
        rng.gen_range(-half_width..half_width),
        rng.gen_range(-half_width..half_width),
        rng.gen_range(-half_width..half_width),
    )
}

fn random_unit(rng: &mut StdRng) -> Vec3 {
    loop {
        let v = random_point(rng, 1.0);
        let n = v.norm();
        if n > 0.1 && n < 1.0 {
            return v / n;
        }
    }
}

/// Random unit vector perpendicular to the unit vector `u`.
fn random_perpendicular(rng: &mut StdRng, u: &Vec3) -> Vec3 {
    loop {
        let v = random_unit(rng);
        let w = v - u * u.dot(&v);
        if w.norm() > 0.1 {
            return w.normalize();
        }
    }
}

/// Rodrigues rotation of `v` about the unit `axis` by `angle` (rad).
fn rotate(v: &Vec3, axis: &Vec3, angle: f64) -> Vec3 {
    let (sin, cos) = angle.sin_cos();
    v * cos + axis.cross(v) * sin + axis * (axis.dot(v) * (1.0 - cos))
}

fn random_radius(rng: &mut StdRng) -> f64 {
    if rng.gen_bool(0.1) {
        0.0
    } else {
        rng.gen_range(0.0..0.3)
    }
}

fn case(family: &'static str, c1: Capsule, c2: Capsule) -> Case {
    Case {
        family,
        c1,
        c2,
        exact_distance: None,
    }
}

fn generic_case(rng: &mut StdRng) -> Case {
    let c1 = Capsule::new(
        random_point(rng, 1.0),
        random_point(rng, 1.0),
        random_radius(rng),
    );
    let c2 = Capsule::new(
        random_point(rng, 1.0),
        random_point(rng, 1.0),
        random_radius(rng),
    );
    case("generic", c1, c2)
}

fn near_parallel_case(rng: &mut StdRng) -> Case {
    let a1 = random_point(rng, 1.0);
    let u = random_unit(rng);
    let len1 = rng.gen_range(0.05..1.5);
    let angle = 10f64.powf(rng.gen_range(-12.0..-3.0)) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
    let u2 = rotate(&u, &random_perpendicular(rng, &u), angle);
    let offset = if rng.gen_bool(0.2) {
        0.0
    } else {
        rng.gen_range(0.0..0.5)
    };
    let a2 = a1 + random_perpendicular(rng, &u) * offset + u * (rng.gen_range(-1.0..1.0) * len1);
    let len2 = rng.gen_range(0.05..1.5) * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
    let c1 = Capsule::new(a1, a1 + u * len1, random_radius(rng));
    let c2 = Capsule::new(a2, a2 + u2 * len2, random_radius(rng));
    case("near-parallel", c1, c2)
}

fn parallel_case(rng: &mut StdRng) -> Case {
    let a1 = random_point(rng, 1.0);
    let axis_aligned = rng.gen_bool(0.5);
    let d1 = if axis_aligned {
        let mut d = Vec3::zeros();
        d[rng.gen_range(0..3)] = rng.gen_range(0.05..1.5);
        d
    } else {
        random_unit(rng) * rng.gen_range(0.05..1.5)
    };
    let collinear = rng.gen_bool(0.5);
    let (start, end) = if collinear {
        (rng.gen_range(-0.5..0.5), rng.gen_range(0.5..1.5))
    } else {
        (rng.gen_range(-1.5..1.5), rng.gen_range(-1.5..1.5))
    };
    let (start, end) = if rng.gen_bool(0.5) {
        (start, end)
    } else {
        (end, start)
    };
    let shift = if collinear {
        Vec3::zeros()
    } else if axis_aligned {
        let mut s = random_point(rng, 0.5);
        let k = d1.iamax();
        s[k] = 0.0;
        s
    } else {
        random_perpendicular(rng, &d1.normalize()) * rng.gen_range(0.0..0.5)
    };
    let c1 = Capsule::new(a1, a1 + d1, random_radius(rng));
    let c2 = Capsule::new(
        a1 + shift + d1 * start,
        a1 + shift + d1 * end,
        random_radius(rng),
    );
    case(if collinear { "collinear" } else { "parallel" }, c1, c2)
}

fn crossing_case(rng: &mut StdRng) -> Case {
    let x = random_point(rng, 1.0);
    let through = |rng: &mut StdRng| {
        let u = random_unit(rng);
        let len = rng.gen_range(0.05..1.5);
        let a = x - u * (len * rng.gen_range(0.0..1.0));
        Capsule::new(a, a + u * len, random_radius(rng))
    };
    let c1 = through(rng);
    let c2 = through(rng);
    case("crossing", c1, c2)
}

/// Pairs whose surface distance is 0 by construction: the axes' common perpendicular joins
/// interior points and has length r1 + r2 (segment-segment), or a sphere sits at r1 + r2 from an
/// interior axis point perpendicular to the axis (segment-sphere).
fn touching_case(rng: &mut StdRng) -> Case {
    let (r1, r2) = (rng.gen_range(0.01..0.3), rng.gen_range(0.01..0.3));
    let u1 = random_unit(rng);
    let len1 = rng.gen_range(0.05..1.5);
    let a1 = random_point(rng, 1.0);
    let p = a1 + u1 * (len1 * rng.gen_range(0.05..0.95));
    let c1 = Capsule::new(a1, a1 + u1 * len1, r1);
    let c2 = if rng.gen_bool(0.5) {
        Capsule::sphere(p + random_perpendicular(rng, &u1) * (r1 + r2), r2)
    } else {
        let u2 = loop {
            let u = random_unit(rng);
            if u.cross(&u1).norm() > 0.2 {
                break u;
            }
        };
        let q = p + u1.cross(&u2).normalize() * (r1 + r2);
        let len2 = rng.gen_range(0.05..1.5);
        let a2 = q - u2 * (len2 * rng.gen_range(0.05..0.95));
        Capsule::new(a2, a2 + u2 * len2, r2)
    };
    Case {
        family: "touching",
        c1,
        c2,
        exact_distance: Some(0.0),
    }
}

fn degenerate_case(rng: &mut StdRng) -> Case {
    let sphere = |rng: &mut StdRng| Capsule::sphere(random_point(rng, 1.0), random_radius(rng));
    let (c1, c2) = match rng.gen_range(0..3) {
        0 => (sphere(rng), generic_case(rng).c2),
        1 => (generic_case(rng).c1, sphere(rng)),
        _ => (sphere(rng), sphere(rng)),
    };
    case("degenerate", c1, c2)
}

fn very_short_case(rng: &mut StdRng) -> Case {
    let a1 = random_point(rng, 1.0);
    let c1 = Capsule::new(a1, a1 + random_unit(rng) * 1e-10, random_radius(rng));
    let c2 = match rng.gen_range(0..3) {
        // Another very short segment right next to it (distances of order 1e-10).
        0 => {
            let a2 = a1 + random_point(rng, 3e-10);
            Capsule::new(a2, a2 + random_unit(rng) * 1e-10, random_radius(rng))
        }
        // A long segment passing very close by.
        1 => {
            let u = random_unit(rng);
            let a2 = a1 + random_point(rng, 1e-9) - u * rng.gen_range(0.0..1.0);
            Capsule::new(a2, a2 + u, random_radius(rng))
        }
        _ => generic_case(rng).c2,
    };
    if rng.gen_bool(0.5) {
        case("very-short", c1, c2)
    } else {
        case("very-short", c2, c1)
    }
}

fn generated_cases() -> Vec<Case> {
    let mut rng = StdRng::seed_from_u64(0x05af_e5e7);
    (0..PAIR_COUNT)
        .map(|i| match i % 7 {
            0 => generic_case(&mut rng),
            1 => near_parallel_case(&mut rng),
            2 => parallel_case(&mut rng),
            3 => crossing_case(&mut rng),
            4 => touching_case(&mut rng),
            5 => degenerate_case(&mut rng),
            _ => very_short_case(&mut rng),
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[test]
fn capsule_distance_matches_brute_force_oracle_on_random_families() {
    let mut worst = 0.0f64;
    let mut families = std::collections::BTreeMap::<&str, usize>::new();
    for (i, c) in generated_cases().iter().enumerate() {
        let contact = capsule_distance(&c.c1, &c.c2);
        let expected = oracle_axis_distance(&c.c1, &c.c2) - c.c1.radius - c.c2.radius;
        let error = (contact.distance - expected).abs();
        worst = worst.max(error);
        assert!(
            error <= DISTANCE_TOLERANCE,
            "pair {i} ({}): distance {} vs oracle {expected} (error {error:e}); {:?} {:?}",
            c.family,
            contact.distance,
            c.c1,
            c.c2
        );
        if let Some(exact) = c.exact_distance {
            let error = (contact.distance - exact).abs();
            assert!(
                error <= DISTANCE_TOLERANCE,
                "pair {i}: touching by construction, got {error:e}"
            );
        }
        *families.entry(c.family).or_default() += 1;
    }
    eprintln!("oracle: {PAIR_COUNT} pairs {families:?}, worst |error| = {worst:e} m");
}

/// parry's capsule distance: GJK on the two capsules as support maps (curved shapes, so it
/// stops at a relative gap; its witness points lie in the shapes, so it never undercuts the
/// true distance).
fn parry_capsule_distance(c1: &Capsule, c2: &Capsule) -> f64 {
    let to_parry = |c: &Capsule| {
        parry3d_f64::shape::Capsule::new(
            parry_vector(&c.segment.a),
            parry_vector(&c.segment.b),
            c.radius,
        )
    };
    parry_distance(&to_parry(c1), &to_parry(c2))
}

/// parry's analytic segment-segment distance of the axes (Ericson's formula with its own
/// collinearity test) minus both radii, clamped at 0 like parry's capsule distance.
fn parry_axis_surface_distance(c1: &Capsule, c2: &Capsule) -> f64 {
    let to_parry = |c: &Capsule| {
        parry3d_f64::shape::Segment::new(parry_vector(&c.segment.a), parry_vector(&c.segment.b))
    };
    (parry_distance(&to_parry(c1), &to_parry(c2)) - c1.radius - c2.radius).max(0.0)
}

fn parry_vector(v: &Vec3) -> parry3d_f64::math::Vector {
    parry3d_f64::math::Vector::new(v.x, v.y, v.z)
}

fn parry_distance(g1: &dyn parry3d_f64::shape::Shape, g2: &dyn parry3d_f64::shape::Shape) -> f64 {
    use parry3d_f64::math::Pose;
    parry3d_f64::query::distance(&Pose::IDENTITY, g1, &Pose::IDENTITY, g2)
        .expect("parry supports the pair")
        .distance
}

/// Sine of the angle between two proper axes, `None` when either is shorter than TOLERANCE.
fn axis_angle_sine(c1: &Capsule, c2: &Capsule) -> Option<f64> {
    let d1 = c1.segment.b - c1.segment.a;
    let d2 = c2.segment.b - c2.segment.a;
    let (n1, n2) = (d1.norm(), d2.norm());
    (n1 >= TOLERANCE && n2 >= TOLERANCE).then(|| d1.cross(&d2).norm() / (n1 * n2))
}

#[test]
fn capsule_distance_matches_parry_on_random_families() {
    // Axis angles whose sine is in this window are where parry's own segment formula is off by
    // more than 1e-9 m: its `a e - b^2` loses accuracy to cancellation near the top and its
    // collinearity test switches to s = 0 (error up to length * sine) near the bottom -- the
    // bug class this module guards against. The oracle test covers those pairs exactly; here
    // they are only checked against parry's upper bound.
    const PARRY_ILL_CONDITIONED_SINE: std::ops::Range<f64> = 1e-10..1e-6;
    let (mut worst_axis, mut worst_gjk, mut worst_parry_excess) = (0.0f64, 0.0f64, 0.0f64);
    let (mut compared, mut separated, mut ill_conditioned) = (0usize, 0usize, 0usize);
    for (i, c) in generated_cases().iter().enumerate() {
        let ours = capsule_distance(&c.c1, &c.c2).distance.max(0.0);
        let axis = parry_axis_surface_distance(&c.c1, &c.c2);
        let gjk = parry_capsule_distance(&c.c1, &c.c2);
        let context = format!("pair {i} ({}): {:?} {:?}", c.family, c.c1, c.c2);
        // A positive parry result is a distance between actual points of the shapes: an upper
        // bound. (GJK may report 0, "intersection", for a gap below ~1e-9 m.)
        assert!(
            ours <= axis + 1e-12,
            "ours {ours} above parry axis {axis}; {context}"
        );
        assert!(
            gjk == 0.0 || ours <= gjk + 1e-12,
            "ours {ours} above GJK {gjk}; {context}"
        );
        worst_gjk = worst_gjk.max((gjk - ours).abs());
        assert!(
            (gjk - ours).abs() <= 1e-4,
            "GJK {gjk} vs ours {ours}; {context}"
        );
        let near_parallel = axis_angle_sine(&c.c1, &c.c2)
            .is_some_and(|sine| PARRY_ILL_CONDITIONED_SINE.contains(&sine));
        if near_parallel {
            ill_conditioned += 1;
            worst_parry_excess = worst_parry_excess.max(axis - ours);
            continue;
        }
        let error = (ours - axis).abs();
        worst_axis = worst_axis.max(error);
        assert!(
            error <= DISTANCE_TOLERANCE,
            "ours {ours} vs parry {axis} (error {error:e}); {context}"
        );
        compared += 1;
        separated += usize::from(ours > 0.0);
    }
    eprintln!(
        "parry: {compared} pairs ({separated} separated) within {worst_axis:e} m of parry's \
         segment distance; {ill_conditioned} near-parallel pairs where parry is up to \
         {worst_parry_excess:e} m above ours (and the oracle); parry GJK within {worst_gjk:e} m"
    );
    assert!(compared >= 9000, "too few pairs compared: {compared}");
}

fn assert_on_segment(x: &Vec3, segment: &Segment, what: &str) {
    let d = oracle_point_segment(p3(x), p3(&segment.a), p3(&segment.b));
    assert!(d <= 1e-12, "{what} is {d:e} m off its segment");
}

fn assert_witnesses_consistent(c1: &Capsule, c2: &Capsule, contact: &CapsuleContact) {
    assert!((0.0..=1.0).contains(&contact.s) && (0.0..=1.0).contains(&contact.t));
    let p = contact.axis_point1;
    let q = contact.axis_point2;
    assert!((p - c1.segment.point_at(contact.s)).norm() <= 1e-12);
    assert!((q - c2.segment.point_at(contact.t)).norm() <= 1e-12);
    assert_on_segment(&p, &c1.segment, "axis_point1");
    assert_on_segment(&q, &c2.segment, "axis_point2");
    assert!(((q - p).norm() - contact.axis_distance).abs() <= 1e-12);
    assert!((contact.distance - (contact.axis_distance - c1.radius - c2.radius)).abs() <= 1e-12);
    assert!(
        (contact.normal.norm() - 1.0).abs() <= 1e-12,
        "normal not unit"
    );
    if contact.axis_distance >= TOLERANCE {
        let expected = (q - p) / (q - p).norm();
        assert!(
            (contact.normal - expected).norm() <= 1e-12,
            "normal not along q - p"
        );
    }
}

#[test]
fn witness_points_parameters_and_normal_are_consistent() {
    for c in generated_cases() {
        let contact = capsule_distance(&c.c1, &c.c2);
        assert_witnesses_consistent(&c.c1, &c.c2, &contact);
        let closest = segment_closest_points(&c.c1.segment, &c.c2.segment);
        assert_eq!(closest.distance, contact.axis_distance);
        assert_eq!((closest.s, closest.t), (contact.s, contact.t));
    }
}

#[test]
fn point_segment_closest_matches_oracle() {
    let mut rng = StdRng::seed_from_u64(7);
    for i in 0..2000 {
        let a = random_point(&mut rng, 1.0);
        let b = match i % 4 {
            0 => a,
            1 => a + random_unit(&mut rng) * 1e-10,
            _ => random_point(&mut rng, 1.0),
        };
        let segment = Segment::new(a, b);
        let x = random_point(&mut rng, 1.5);
        let closest = point_segment_closest(&x, &segment);
        let expected = oracle_point_segment(p3(&x), p3(&a), p3(&b));
        assert!((closest.distance - expected).abs() <= 1e-12);
        assert!((closest.q - segment.point_at(closest.t)).norm() <= 1e-15);
        assert!(((closest.q - x).norm() - closest.distance).abs() <= 1e-15);
    }
}

/// Angles (rad) from -1e-3 to 1e-3: a uniform grid plus a logarithmic ladder down to 1e-15 on
/// both sides, and 0 itself.
fn angles_through_parallel() -> Vec<f64> {
    let mut angles: Vec<f64> = (-400..=400).map(|k| f64::from(k) * 2.5e-6).collect();
    for k in 12..=60 {
        let a = 10f64.powf(-f64::from(k) / 4.0);
        angles.push(a);
        angles.push(-a);
    }
    angles.push(0.0);
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    angles
}

/// Rotate segment 2 about `axis` through its midpoint across exactly parallel with segment 1:
/// the distance is Lipschitz in the angle (no point moves faster than length * angle) and
/// equals the oracle at every sample.
fn assert_continuous_through_parallel(s1: Segment, s2: Segment, axis: Vec3) {
    let axis = axis.normalize();
    let mid = (s2.a + s2.b) * 0.5;
    let length = (s2.b - s2.a).norm();
    let mut previous: Option<(f64, f64)> = None;
    for angle in angles_through_parallel() {
        let rotated = Segment::new(
            mid + rotate(&(s2.a - mid), &axis, angle),
            mid + rotate(&(s2.b - mid), &axis, angle),
        );
        let d = segment_closest_points(&s1, &rotated).distance;
        let oracle = oracle_segment_distance(p3(&s1.a), p3(&s1.b), p3(&rotated.a), p3(&rotated.b));
        assert!(
            (d - oracle).abs() <= DISTANCE_TOLERANCE,
            "angle {angle:e}: {d} vs oracle {oracle}"
        );
        if let Some((previous_angle, previous_d)) = previous {
            let bound = length * (angle - previous_angle).abs() + 1e-12;
            assert!(
                (d - previous_d).abs() <= bound,
                "jump {:e} > {bound:e} between angles {previous_angle:e} and {angle:e}",
                (d - previous_d).abs()
            );
        }
        previous = Some((angle, d));
    }
}

#[test]
fn distance_is_continuous_through_parallel() {
    let x = Vec3::x();
    let origin = Vec3::zeros();
    let s1 = Segment::new(origin, x);
    // Offset overlapping pair turning in its plane (closest pair flips from one end to the other).
    let s2 = Segment::new(Vec3::new(0.2, 0.3, 0.0), Vec3::new(0.9, 0.3, 0.0));
    assert_continuous_through_parallel(s1, s2, Vec3::z());
    // Turning about the offset direction: skew lines at constant distance 0.3.
    assert_continuous_through_parallel(s1, s2, Vec3::y());
    // Collinear overlap: the axes cross at the pivot for every angle (distance 0).
    let collinear = Segment::new(Vec3::new(0.3, 0.0, 0.0), Vec3::new(1.1, 0.0, 0.0));
    assert_continuous_through_parallel(s1, collinear, Vec3::z());
    // Partial overlap, general offset and tilt axis.
    let partial = Segment::new(Vec3::new(0.7, 0.2, 0.1), Vec3::new(1.7, 0.2, 0.1));
    assert_continuous_through_parallel(s1, partial, Vec3::new(0.0, 0.6, 0.8));
    // Antiparallel pair in a generic direction, nearly touching.
    let u = Vec3::new(1.0, 2.0, 3.0).normalize();
    let a = Vec3::new(0.31, -0.17, 0.52);
    let w = unit_perpendicular(&u);
    let s1 = Segment::new(a, a + u * 0.8);
    let s2 = Segment::new(a + w * 1e-7 + u * 1.1, a + w * 1e-7 + u * 0.4);
    assert_continuous_through_parallel(s1, s2, u.cross(&w));
    assert_continuous_through_parallel(s1, s2, w);
}

/// The formula as commonly transcribed (and as the authors' Matlab used it): line parameters
/// from `a e - b^2` with no degenerate branches and no reprojection after clamping.
fn naive_segment_distance(s1: &Segment, s2: &Segment) -> f64 {
    let (d1, d2, r) = (s1.b - s1.a, s2.b - s2.a, s1.a - s2.a);
    let (a, b, c, e, f) = (
        d1.dot(&d1),
        d1.dot(&d2),
        d1.dot(&r),
        d2.dot(&d2),
        d2.dot(&r),
    );
    let s = ((b * f - c * e) / (a * e - b * b)).clamp(0.0, 1.0);
    let t = ((b * s + f) / e).clamp(0.0, 1.0);
    (s1.point_at(s) - s2.point_at(t)).norm()
}

#[test]
fn forearm_head_pair_not_missed_near_parallel() {
    // Human head (sphere r = 0.30 at 1.5 m) against a robot forearm capsule (0.55 m, r = 0.11)
    // passing in front of it at head height: by hand the closest axis point is (0.6, 0, 1.6).
    let head = Capsule::sphere(Vec3::new(0.0, 0.0, 1.5), 0.30);
    let forearm = Capsule::new(Vec3::new(0.6, -0.2, 1.6), Vec3::new(0.6, 0.35, 1.6), 0.11);
    let expected = 0.37f64.sqrt() - 0.41;
    for (c1, c2) in [(&head, &forearm), (&forearm, &head)] {
        let contact = capsule_distance(c1, c2);
        assert!(
            (contact.distance - expected).abs() <= 1e-15,
            "{}",
            contact.distance
        );
        assert_witnesses_consistent(c1, c2, &contact);
        // The naive formula divides 0 by 0 for the sphere: NaN, which a `min` over pairs skips.
        assert!(naive_segment_distance(&c1.segment, &c2.segment).is_nan());
    }

    // Two forearm-like capsules, nearly parallel, overlapping by half: true axis distance 0.2.
    // Where the lines meet far beyond one end, the naive formula clamps s to the wrong end and
    // reports 0.54 m on one side of parallel: a jump of 0.34 m, a missed danger.
    let mut naive_missed = 0;
    let s1 = Segment::new(Vec3::zeros(), Vec3::x());
    for angle in angles_through_parallel() {
        let s2 = Segment::new(
            Vec3::new(0.5, 0.2, 0.0),
            Vec3::new(0.5 + angle.cos(), 0.2 + angle.sin(), 0.0),
        );
        let oracle = oracle_segment_distance(p3(&s1.a), p3(&s1.b), p3(&s2.a), p3(&s2.b));
        let d = segment_closest_points(&s1, &s2).distance;
        assert!(
            (d - oracle).abs() <= DISTANCE_TOLERANCE,
            "angle {angle:e}: {d} vs {oracle}"
        );
        let naive = naive_segment_distance(&s1, &s2);
        if naive.is_nan() || naive > oracle + 0.1 {
            naive_missed += 1;
        }
    }
    assert!(
        naive_missed > 0,
        "the configuration must trap the naive formula"
    );
}

#[test]
fn touching_axes_get_the_documented_deterministic_normal() {
    // Crossing axes: d1 x d2.
    let c1 = Capsule::new(Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), 0.1);
    let c2 = Capsule::new(Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0), 0.2);
    let contact = capsule_distance(&c1, &c2);
    assert_eq!(contact.axis_distance, 0.0);
    assert!((contact.distance + 0.3).abs() <= 1e-15);
    assert_eq!(contact.normal, Vec3::z());
    assert_eq!(capsule_distance(&c2, &c1).normal, -Vec3::z());
    // Collinear overlap: perpendicular to the axis.
    let c3 = Capsule::new(Vec3::new(0.5, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0), 0.1);
    let normal = capsule_distance(&c1, &c3).normal;
    assert!(normal.dot(&Vec3::x()).abs() <= 1e-15 && (normal.norm() - 1.0).abs() <= 1e-15);
    // Sphere centred on an axis: perpendicular to that axis, whichever argument it is.
    let sphere = Capsule::sphere(Vec3::new(0.3, 0.0, 0.0), 0.05);
    for contact in [
        capsule_distance(&sphere, &c1),
        capsule_distance(&c1, &sphere),
    ] {
        assert!(contact.normal.dot(&Vec3::x()).abs() <= 1e-15);
        assert!((contact.normal.norm() - 1.0).abs() <= 1e-15);
    }
    // Two concentric spheres: +z.
    let inner = Capsule::sphere(Vec3::new(0.3, 0.0, 0.0), 0.01);
    let contact = capsule_distance(&sphere, &inner);
    assert_eq!(contact.normal, Vec3::z());
    assert!((contact.distance + 0.06).abs() <= 1e-15);
}

#[test]
fn separated_spheres_follow_the_center_line() {
    let c1 = Capsule::sphere(Vec3::new(1.0, 2.0, 3.0), 0.5);
    let c2 = Capsule::sphere(Vec3::new(4.0, 6.0, 3.0), 1.0);
    let contact = capsule_distance(&c1, &c2);
    assert_eq!(contact.axis_distance, 5.0);
    assert_eq!(contact.distance, 3.5);
    assert!((contact.normal - Vec3::new(0.6, 0.8, 0.0)).norm() <= 1e-15);
}
