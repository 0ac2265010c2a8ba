//! The units the two FMUs use, with their SI base-unit exponents for `<UnitDefinitions>`.

use crate::variable::PerElement;

/// Exponents of the SI base units (and `rad`) of one unit, as FMI 2.0 `<BaseUnit>` writes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub rad: i8,
}

/// A named unit (`unit="..."` on a Real) and its definition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    pub name: &'static str,
    pub base: BaseUnit,
    /// "1" only by convention: the quantity's true unit is mixed or undefined (a gain that
    /// multiplies quantities of several units). FMI 2.0 writes "1"; FMI 3.0 declares no unit.
    pub conventional: bool,
}

const fn unit(name: &'static str, kg: i8, m: i8, s: i8, a: i8, rad: i8) -> Unit {
    Unit {
        name,
        base: BaseUnit { kg, m, s, a, rad },
        conventional: false,
    }
}

/// Dimensionless (a ratio, a barrier coordinate, a relative tolerance).
pub const ONE: Unit = unit("1", 0, 0, 0, 0, 0);
/// "1" by convention for a gain or estimate whose true unit is mixed or undefined.
pub const CONVENTIONAL_ONE: Unit = Unit {
    conventional: true,
    ..ONE
};
pub const SECOND: Unit = unit("s", 0, 0, 1, 0, 0);
pub const PER_SECOND: Unit = unit("1/s", 0, 0, -1, 0, 0);
pub const KILOGRAM: Unit = unit("kg", 1, 0, 0, 0, 0);
pub const METRE: Unit = unit("m", 0, 1, 0, 0, 0);
pub const METRE_PER_SECOND: Unit = unit("m/s", 0, 1, -1, 0, 0);
pub const METRE_PER_SECOND2: Unit = unit("m/s2", 0, 1, -2, 0, 0);
pub const RADIAN: Unit = unit("rad", 0, 0, 0, 0, 1);
pub const RADIAN_PER_SECOND: Unit = unit("rad/s", 0, 0, -1, 0, 1);
pub const AMPERE: Unit = unit("A", 0, 0, 0, 1, 0);
/// V = kg·m²·s⁻³·A⁻¹
pub const VOLT: Unit = unit("V", 1, 2, -3, -1, 0);
/// Ω = kg·m²·s⁻³·A⁻²
pub const OHM: Unit = unit("Ohm", 1, 2, -3, -2, 0);
/// H = kg·m²·s⁻²·A⁻²
pub const HENRY: Unit = unit("H", 1, 2, -2, -2, 0);
/// N·m = kg·m²·s⁻² (torque, per radian of a revolute joint)
pub const NEWTON_METRE: Unit = unit("N.m", 1, 2, -2, 0, 0);
/// N = kg·m·s⁻²
pub const NEWTON: Unit = unit("N", 1, 1, -2, 0, 0);
/// V·s/rad (back-EMF constant of a revolute joint's motor)
pub const VOLT_SECOND_PER_RADIAN: Unit = unit("V.s/rad", 1, 2, -2, -1, -1);
/// V·s/m (back-EMF constant of the prismatic joint's motor)
pub const VOLT_SECOND_PER_METRE: Unit = unit("V.s/m", 1, 1, -2, -1, 0);
/// N·m/A (torque constant)
pub const NEWTON_METRE_PER_AMPERE: Unit = unit("N.m/A", 1, 2, -2, -1, 0);
/// N/A (force constant of the prismatic joint's motor)
pub const NEWTON_PER_AMPERE: Unit = unit("N/A", 1, 1, -2, -1, 0);

/// Per-joint units of the RRP arm: joints 1 and 2 revolute, joint 3 prismatic.
pub const JOINT_POSITION: PerElement<Unit> = PerElement::Joints([RADIAN, RADIAN, METRE]);
pub const JOINT_VELOCITY: PerElement<Unit> =
    PerElement::Joints([RADIAN_PER_SECOND, RADIAN_PER_SECOND, METRE_PER_SECOND]);
pub const JOINT_FORCE: PerElement<Unit> = PerElement::Joints([NEWTON_METRE, NEWTON_METRE, NEWTON]);
pub const JOINT_TORQUE_CONSTANT: PerElement<Unit> = PerElement::Joints([
    NEWTON_METRE_PER_AMPERE,
    NEWTON_METRE_PER_AMPERE,
    NEWTON_PER_AMPERE,
]);
pub const JOINT_BACK_EMF_CONSTANT: PerElement<Unit> = PerElement::Joints([
    VOLT_SECOND_PER_RADIAN,
    VOLT_SECOND_PER_RADIAN,
    VOLT_SECOND_PER_METRE,
]);
