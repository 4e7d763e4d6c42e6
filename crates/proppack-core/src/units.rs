//! Length units: the one place where proppack names the unit of a pack's
//! lengths (the packer itself never converts: lengths are in one unit of
//! the caller's choice, millimetres by convention).
//!
//! Units matter where numbers leave that unit: LAMMPS/LIGGGHTS data files
//! (SI), and permeability and conductivity (m^2, darcy, mD.ft).

use std::fmt;

use crate::math::Real;

/// A unit of length.
///
/// # Example
/// ```
/// use proppack_core::LengthUnit;
/// assert_eq!(LengthUnit::Millimetre.metres(), 1e-3);
/// assert_eq!(LengthUnit::from_symbol("µm"), Some(LengthUnit::Micrometre));
/// assert_eq!(LengthUnit::Foot.decimal_exponent(), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    /// Metre (SI; LAMMPS `units si`).
    Metre,
    /// Centimetre (LAMMPS `units cgs`).
    Centimetre,
    /// Millimetre: proppack's convention, the CLI's and the docs' unit.
    #[default]
    Millimetre,
    /// Micrometre (LAMMPS `units micro`; image voxels, fine grains).
    Micrometre,
    /// Inch (0.0254 m).
    Inch,
    /// Foot (0.3048 m).
    Foot,
}

impl LengthUnit {
    /// Every unit.
    pub const ALL: [LengthUnit; 6] = [
        LengthUnit::Metre,
        LengthUnit::Centimetre,
        LengthUnit::Millimetre,
        LengthUnit::Micrometre,
        LengthUnit::Inch,
        LengthUnit::Foot,
    ];

    /// The metric units: those a decimal point shift converts exactly.
    pub const METRIC: [LengthUnit; 4] =
        [LengthUnit::Metre, LengthUnit::Centimetre, LengthUnit::Millimetre, LengthUnit::Micrometre];

    /// Metres per unit.
    pub const fn metres(self) -> Real {
        match self {
            LengthUnit::Metre => 1.0,
            LengthUnit::Centimetre => 1e-2,
            LengthUnit::Millimetre => 1e-3,
            LengthUnit::Micrometre => 1e-6,
            LengthUnit::Inch => 0.0254,
            LengthUnit::Foot => 0.3048,
        }
    }

    /// The unit as a power of ten of a metre (`Some(-3)` for millimetres),
    /// `None` for inches and feet.
    pub const fn decimal_exponent(self) -> Option<i32> {
        match self {
            LengthUnit::Metre => Some(0),
            LengthUnit::Centimetre => Some(-2),
            LengthUnit::Millimetre => Some(-3),
            LengthUnit::Micrometre => Some(-6),
            LengthUnit::Inch | LengthUnit::Foot => None,
        }
    }

    /// The symbol: `m`, `cm`, `mm`, `um`, `in`, `ft`.
    pub const fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Metre => "m",
            LengthUnit::Centimetre => "cm",
            LengthUnit::Millimetre => "mm",
            LengthUnit::Micrometre => "um",
            LengthUnit::Inch => "in",
            LengthUnit::Foot => "ft",
        }
    }

    /// The unit with the given symbol ([`LengthUnit::symbol`], or `µm`).
    pub fn from_symbol(symbol: &str) -> Option<LengthUnit> {
        match symbol {
            "µm" | "μm" => Some(LengthUnit::Micrometre),
            s => LengthUnit::ALL.into_iter().find(|u| u.symbol() == s),
        }
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}
