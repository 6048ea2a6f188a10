//! Names of the measured (reduced) quantities; they match `theory::Quantity`
//! names wherever theory predicts the same thing, so figures join the two
//! tables on `quantity`.

/// A quantity `reduce` can estimate from trajectories.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ReducedQuantity {
    /// Steady temperature T_s (units T(0)).
    Ts,
    /// Thermal speed v_s = sqrt(2 T_s / m).
    Vs,
    /// B_ij(0), eq. defB, for i <= j in {2, 3, 4} (b = 1, c^2, c_x c_y, c_y^2).
    B0(u8, u8),
    /// One-particle moments <c^4>, <c^2 c_x c_y>, ... (eq. momentos).
    Moment(Moment),
    /// Two-time B_ii(s), raw, for i in {2, 3}.
    Bs(u8),
    /// Two-time B_ii(s) / B_ii(0).
    BsNorm(u8),
}

/// The one-particle moments of eq. momentos, in the paper's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Moment {
    C4,
    C2CxCy,
    C2Cy2,
    Cx2Cy2,
    CxCy3,
    Cy4,
}

impl Moment {
    pub const ALL: [Moment; 6] = [Moment::C4, Moment::C2CxCy, Moment::C2Cy2, Moment::Cx2Cy2, Moment::CxCy3, Moment::Cy4];

    pub fn name(self) -> &'static str {
        match self {
            Moment::C4 => "c4",
            Moment::C2CxCy => "c2cxcy",
            Moment::C2Cy2 => "c2cy2",
            Moment::Cx2Cy2 => "cx2cy2",
            Moment::CxCy3 => "cxcy3",
            Moment::Cy4 => "cy4",
        }
    }
}

impl ReducedQuantity {
    pub const ALL: [ReducedQuantity; 18] = [
        ReducedQuantity::Ts,
        ReducedQuantity::Vs,
        ReducedQuantity::B0(2, 2),
        ReducedQuantity::B0(2, 3),
        ReducedQuantity::B0(2, 4),
        ReducedQuantity::B0(3, 3),
        ReducedQuantity::B0(3, 4),
        ReducedQuantity::B0(4, 4),
        ReducedQuantity::Moment(Moment::C4),
        ReducedQuantity::Moment(Moment::C2CxCy),
        ReducedQuantity::Moment(Moment::C2Cy2),
        ReducedQuantity::Moment(Moment::Cx2Cy2),
        ReducedQuantity::Moment(Moment::CxCy3),
        ReducedQuantity::Moment(Moment::Cy4),
        ReducedQuantity::Bs(2),
        ReducedQuantity::Bs(3),
        ReducedQuantity::BsNorm(2),
        ReducedQuantity::BsNorm(3),
    ];

    pub fn name(self) -> &'static str {
        use ReducedQuantity::*;
        match self {
            Ts => "T_s",
            Vs => "v_s",
            B0(2, 2) => "B22_0",
            B0(2, 3) => "B23_0",
            B0(2, 4) => "B24_0",
            B0(3, 3) => "B33_0",
            B0(3, 4) => "B34_0",
            B0(4, 4) => "B44_0",
            B0(..) => unreachable!("B0 is built only from ALL"),
            Moment(m) => m.name(),
            Bs(2) => "B22_s",
            Bs(3) => "B33_s",
            BsNorm(2) => "B22_s_norm",
            BsNorm(3) => "B33_s_norm",
            Bs(_) | BsNorm(_) => unreachable!("Bs is built only from ALL"),
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        ReducedQuantity::ALL.into_iter().find(|q| q.name() == name)
    }

    pub fn is_two_time(self) -> bool {
        matches!(self, ReducedQuantity::Bs(_) | ReducedQuantity::BsNorm(_))
    }
}

/// Collisions per particle per unit of s = t v_s n sigma in the measurement window, written for
/// every (source, alpha) with T_s, v_s and the kinetic P_xy,s/(n T_s), P_yy,s/(n T_s) (the steady state).
pub const COLLISION_RATE: &str = "nu_s";

/// The correlation part C_ij = B_ij(0) - <b_i b_j|chi> of each B_ij(0) (eq. defB): (name, B_ij(0),
/// the one-particle moment <b_i b_j|chi>). The names are `theory::Quantity`'s (eq. cij). Written for
/// every (source, alpha), so that a gap in B_ij(0) splits into its one-particle and correlation parts.
pub const CORRELATION_PARTS: [(&str, &str, &str); 6] = [
    ("C22", "B22_0", "c4"),
    ("C23", "B23_0", "c2cxcy"),
    ("C24", "B24_0", "c2cy2"),
    ("C33", "B33_0", "cx2cy2"),
    ("C34", "B34_0", "cxcy3"),
    ("C44", "B44_0", "cy4"),
];

/// The `source` of the `measured` theory route's rows (the label of the run with
/// `final_velocities` in `figures/runs.toml`).
pub const MEASURED_SOURCE: &str = "measured";

/// Name of the diagnostic row written for every (source, alpha).
pub const N_UNSTABLE: &str = "n_unstable";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        for q in ReducedQuantity::ALL {
            assert_eq!(ReducedQuantity::from_name(q.name()), Some(q));
        }
        let mut names: Vec<_> = ReducedQuantity::ALL.iter().map(|q| q.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), ReducedQuantity::ALL.len());
    }
}
