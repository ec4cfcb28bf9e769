//! The rapier side of the knuckle-boom crane (paper IV §3, Fig. 4 and 6,
//! seed 000): pedestal (2 segments), king (lumped on the pedestal top),
//! inner jib (5 segments), intermediate jib, outer jib (4 segments) with the
//! gripping yoke and payload lumped on its tip, and the three cylinders as
//! two-point force elements whose barrel and rod masses sit half on each
//! body they join. With `structure.flexible = 0` every member is one rigid
//! body and the pedestal is part of the ground.
//!
//! Paper IV's 12 bodies are pedestal, king, the four jib bodies and the six
//! barrels and pistons; the cylinders close kinematic loops, so here (as in
//! the boom, DESIGN.md Numerics) they are force elements and their masses
//! are lumped, leaving the four degrees of freedom of paper IV eq. 1 minus
//! the yoke's, which its motor holds: three jib joints plus the segment
//! joints.
//!
//! Segment springs: paper IV eq. 2-3 with Table 2 (see [`super::geometry`]),
//! stiffness-proportional damping c = beta_k k (eq. 4). The pedestal is
//! clamped at the foundation (root connection k_s, paper I eq. 4) and its two
//! segments join in series.

use super::geometry::{self as geo, Point};
use super::params::KnuckleParams;
use engine::mechanics::{
    BodyId, BodySpec, JointId, JointSpec, Mechanism, MechanismBuilder, TwoPointElement, Vec3, GRAVITY_DOWN,
};

/// The crane's multibody with the handles a run needs.
pub struct KnuckleMechanism {
    /// The multibody.
    pub mech: Mechanism,
    /// Actuated jib joints: inner (B), intermediate (C), outer (D).
    pub jib_joints: [JointId; 3],
    /// Cylinders 1 (inner), 2 (intermediate), 3 (outer), base to rod eye.
    pub cylinders: [TwoPointElement; 3],
    /// The body carrying the yoke and payload, and the yoke's centre of gravity on it.
    pub yoke: (BodyId, Vec3),
}

/// Mass, first moment and inertia about the body origin, accumulated part by part.
#[derive(Clone, Copy, Default)]
struct Lump {
    mass: f64,
    moment: [f64; 2],
    /// Second moments about the origin: sum m x^2, sum m y^2, plus the parts' own
    /// inertia about their centres (z axis; x and y axes of slender parts).
    xx: f64,
    yy: f64,
    own: [f64; 3],
}

impl Lump {
    fn point(&mut self, m: f64, p: Point) {
        self.mass += m;
        self.moment[0] += m * p[0];
        self.moment[1] += m * p[1];
        self.xx += m * p[0] * p[0];
        self.yy += m * p[1] * p[1];
    }

    /// A slender part of mass `m` and length `l` centred at `c`, along x (or
    /// along y when `vertical`).
    fn rod(&mut self, m: f64, c: Point, l: f64, vertical: bool) {
        self.point(m, c);
        let i = m * l * l / 12.0;
        if vertical {
            self.own[0] += i;
            self.own[2] += i;
        } else {
            self.own[1] += i;
            self.own[2] += i;
        }
    }

    fn spec(&self, name: String) -> BodySpec {
        let m = self.mass.max(1e-3);
        let c = [self.moment[0] / m, self.moment[1] / m];
        // Parallel axes: about the centre of gravity.
        let sxx = (self.xx - m * c[0] * c[0]).max(0.0);
        let syy = (self.yy - m * c[1] * c[1]).max(0.0);
        let floor = 1e-3;
        BodySpec {
            name,
            mass: m,
            com: Vec3::new(c[0], c[1], 0.0),
            inertia: Vec3::new(
                (self.own[0] + syy).max(floor),
                (self.own[1] + sxx).max(floor),
                (self.own[2] + sxx + syy).max(floor),
            ),
        }
    }
}

/// Mass of each segment and the centre of its share [m from the root] of a
/// member of total mass `m` whose linear density rises linearly so that the
/// centre of gravity lies at `cog` (a tapered jib with brackets; a
/// uniform density when cog = L/2).
fn segment_masses(m: f64, cog: f64, lengths: &[f64]) -> Vec<(f64, f64)> {
    let total: f64 = lengths.iter().sum();
    // rho(s) = a + b s with int rho = m and int s rho = m cog.
    let (l2, l3) = (total * total / 2.0, total.powi(3) / 3.0);
    let det = total * l3 - l2 * l2;
    let a = (m * l3 - m * cog * l2) / det;
    let b = (total * m * cog - l2 * m) / det;
    let mut s0 = 0.0;
    lengths
        .iter()
        .map(|&l| {
            let s1 = s0 + l;
            let mi = a * l + 0.5 * b * (s1 * s1 - s0 * s0);
            let first = 0.5 * a * (s1 * s1 - s0 * s0) + b * (s1.powi(3) - s0.powi(3)) / 3.0;
            let c = first / mi;
            s0 = s1;
            (mi, c)
        })
        .collect()
}

/// One member's bodies while it is being built.
struct Member {
    /// Body of each segment.
    bodies: Vec<BodyId>,
    /// Start (arc length) of each segment [m].
    starts: Vec<f64>,
}

impl Member {
    /// Body and local point of the point `p` (x = arc length, y across) of the member frame.
    fn locate(&self, p: Point) -> (BodyId, Vec3) {
        let k = self.starts.iter().rposition(|&s| p[0] >= s).unwrap_or(0);
        (self.bodies[k], Vec3::new(p[0] - self.starts[k], p[1], 0.0))
    }
}

/// Segment lumps of a member: the distributed mass and the extra masses on it.
fn member_lumps(m: f64, cog: [f64; 2], lengths: &[f64], extras: &[(Point, f64)]) -> (Vec<Lump>, Vec<f64>) {
    let mut starts = Vec::with_capacity(lengths.len());
    let mut s = 0.0;
    for &l in lengths {
        starts.push(s);
        s += l;
    }
    let mut lumps = vec![Lump::default(); lengths.len()];
    for (k, (mi, c)) in segment_masses(m, cog[0], lengths).into_iter().enumerate() {
        lumps[k].rod(mi, [c - starts[k], cog[1]], lengths[k], false);
    }
    for &(p, mass) in extras {
        let k = starts.iter().rposition(|&s| p[0] >= s).unwrap_or(0);
        lumps[k].point(mass, [p[0] - starts[k], p[1]]);
    }
    (lumps, starts)
}

/// Builds the crane with every joint at zero (all jibs horizontal, the
/// pedestal straight); [`super::statics`] then puts it in its starting pose.
pub fn build(prm: &KnuckleParams) -> KnuckleMechanism {
    let flexible = prm.structure.flexible >= 0.5;
    let bo = &prm.bodies;
    let scale = prm.structure.stiffness_scale;
    let mut b = MechanismBuilder::new(GRAVITY_DOWN, prm.numerics.dt);
    let half = |m: f64| 0.5 * m;
    let (m1, m2, m3) = (
        prm.inner.mounting.mass,
        prm.intermediate.mounting.mass,
        prm.outer.mounting.mass,
    );

    // Pedestal and king. The king sits on the pedestal top A; in the rigid
    // crane both are ground.
    let a = [0.0, geo::PEDESTAL_HEIGHT];
    let king_points = |origin: Point| {
        let at = |p: Point| [origin[0] + p[0], origin[1] + p[1]];
        (at(geo::KING_B), at(geo::KING_F), at(geo::KING_COG))
    };
    let (king_body, b_pin, f_pin) = if flexible {
        let seg_len = geo::PEDESTAL_HEIGHT / 2.0;
        let ks = geo::PEDESTAL_KS * scale;
        let beta = prm.structure.pedestal_damping;
        let mut parent = BodyId::GROUND;
        let mut anchor = Vec3::ZERO;
        let mut last = parent;
        for i in 0..2 {
            let mut lump = Lump::default();
            lump.rod(half(bo.pedestal_mass), [0.0, 0.5 * seg_len], seg_len, true);
            let top_origin = [0.0, seg_len];
            if i == 1 {
                let (_, f, cog) = king_points(top_origin);
                lump.point(bo.king_mass, cog);
                lump.point(half(m1), f);
            }
            let body = b.body(lump.spec(format!("pedestal[{i}]")));
            // Clamped root (k_s), then the series connection k_s / 2 (paper I eq. 3-4).
            let k = if i == 0 { ks } else { 0.5 * ks };
            let mut j = JointSpec::hinge(parent, body, anchor, Vec3::ZERO, Vec3::Z);
            j.stiffness = k;
            j.damping = beta * k;
            b.joint(j);
            parent = body;
            anchor = Vec3::new(0.0, seg_len, 0.0);
            last = body;
        }
        let (bp, fp, _) = king_points([0.0, seg_len]);
        (last, bp, fp)
    } else {
        let (bp, fp, _) = king_points(a);
        (BodyId::GROUND, bp, fp)
    };
    let v3 = |p: Point| Vec3::new(p[0], p[1], 0.0);

    // Inner jib: cylinder 1's rod half at G, cylinder 2's barrel half at H.
    let inner_extras = [(geo::INNER_G, half(m1)), (geo::INNER_H, half(m2))];
    let (inner_lengths, inner_ks): (Vec<f64>, Vec<f64>) = if flexible {
        (geo::INNER_SEGMENTS.to_vec(), geo::INNER_KS.to_vec())
    } else {
        (vec![geo::INNER_LENGTH], vec![f64::INFINITY])
    };
    let (inner, j_inner) = add_member(
        &mut b,
        "inner_jib",
        king_body,
        v3(b_pin),
        (bo.inner_jib_mass, [bo.inner_jib_cog_x, bo.inner_jib_cog_z]),
        &inner_lengths,
        &inner_ks,
        &inner_extras,
        scale,
        prm.structure.inner_jib_damping,
    );
    // Intermediate jib: one rigid body; cylinder 2's rod half at I, cylinder 3's barrel half at J.
    let mut lump = Lump::default();
    lump.rod(
        bo.intermediate_jib_mass,
        [bo.intermediate_jib_cog_x, bo.intermediate_jib_cog_z],
        geo::INTERMEDIATE_LENGTH,
        false,
    );
    lump.point(half(m2), geo::INTERMEDIATE_I);
    lump.point(half(m3), geo::INTERMEDIATE_J);
    let inter = b.body(lump.spec("intermediate_jib".into()));
    let (inner_tip_body, inner_tip) = inner.locate([geo::INNER_LENGTH, 0.0]);
    let j_inter = b.joint(JointSpec::hinge(
        inner_tip_body,
        inter,
        inner_tip,
        Vec3::ZERO,
        Vec3::Z,
    ));
    // Outer jib: cylinder 3's rod half at K; yoke and payload beyond E.
    let load = bo.yoke_mass + bo.payload_mass;
    let yoke_point = [geo::OUTER_LENGTH + bo.yoke_cog_x, 0.0];
    let outer_extras = [(geo::OUTER_K, half(m3)), (yoke_point, load)];
    let (outer_lengths, outer_ks): (Vec<f64>, Vec<f64>) = if flexible {
        (geo::OUTER_SEGMENTS.to_vec(), geo::OUTER_KS.to_vec())
    } else {
        (vec![geo::OUTER_LENGTH], vec![f64::INFINITY])
    };
    let (outer, j_outer) = add_member(
        &mut b,
        "outer_jib",
        inter,
        Vec3::new(geo::INTERMEDIATE_LENGTH, 0.0, 0.0),
        (bo.outer_jib_mass, [bo.outer_jib_cog_x, bo.outer_jib_cog_z]),
        &outer_lengths,
        &outer_ks,
        &outer_extras,
        scale,
        prm.structure.outer_jib_damping,
    );
    let mech = b.build();
    let (g_body, g_local) = inner.locate(geo::INNER_G);
    let (h_body, h_local) = inner.locate(geo::INNER_H);
    let (k_body, k_local) = outer.locate(geo::OUTER_K);
    // F in the king body's frame: the top pedestal segment's (origin at its
    // root joint) or the ground's.
    let f_local = v3(f_pin);
    let cylinders = [
        TwoPointElement {
            body_a: king_body,
            local_a: f_local,
            body_b: g_body,
            local_b: g_local,
        },
        TwoPointElement {
            body_a: h_body,
            local_a: h_local,
            body_b: inter,
            local_b: v3(geo::INTERMEDIATE_I),
        },
        TwoPointElement {
            body_a: inter,
            local_a: v3(geo::INTERMEDIATE_J),
            body_b: k_body,
            local_b: k_local,
        },
    ];
    let yoke = outer.locate(yoke_point);
    KnuckleMechanism {
        mech,
        jib_joints: [j_inner, j_inter, j_outer],
        cylinders,
        yoke,
    }
}

/// Adds a member of segments to `b`: the first joint is the actuated hinge
/// at `anchor` on `parent` (no spring), the others the connection springs
/// of `ks` (paper IV eq. 2, scaled by `scale`) with damping beta_k k. Returns
/// the member and its hinge.
#[allow(clippy::too_many_arguments)]
fn add_member(
    b: &mut MechanismBuilder,
    name: &str,
    parent: BodyId,
    anchor: Vec3,
    (mass, cog): (f64, [f64; 2]),
    lengths: &[f64],
    ks: &[f64],
    extras: &[(Point, f64)],
    scale: f64,
    beta: f64,
) -> (Member, JointId) {
    let (lumps, starts) = member_lumps(mass, cog, lengths, extras);
    let kc = geo::connection_stiffnesses(ks);
    let mut bodies = Vec::with_capacity(lengths.len());
    let mut hinge = None;
    let (mut prev, mut at) = (parent, anchor);
    for (k, lump) in lumps.iter().enumerate() {
        let body = b.body(lump.spec(format!("{name}[{k}]")));
        let mut j = JointSpec::hinge(prev, body, at, Vec3::ZERO, Vec3::Z);
        if k > 0 {
            let stiffness = kc[k - 1] * scale;
            j.stiffness = stiffness;
            j.damping = beta * stiffness;
        }
        let id = b.joint(j);
        if k == 0 {
            hinge = Some(id);
        }
        bodies.push(body);
        prev = body;
        at = Vec3::new(lengths[k], 0.0, 0.0);
    }
    (Member { bodies, starts }, hinge.expect("a member has a segment"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_masses_keep_mass_and_centre() {
        let lengths = [1.2, 2.2, 2.2, 2.2, 2.2];
        let parts = segment_masses(5600.0, 5.4, &lengths);
        let m: f64 = parts.iter().map(|p| p.0).sum();
        let mut s0 = 0.0;
        let mut first = 0.0;
        for (k, (mi, c)) in parts.iter().enumerate() {
            assert!(*mi > 0.0 && *c > s0 && *c < s0 + lengths[k]);
            first += mi * c;
            s0 += lengths[k];
        }
        assert!((m - 5600.0).abs() < 1e-9);
        assert!((first / m - 5.4).abs() < 1e-12);
    }
}
