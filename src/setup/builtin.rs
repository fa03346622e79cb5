//! The built-in cases: the case files of `cases/`, embedded in the binary.

/// Built-in cases, embedded in the binary: (name, TOML source).
pub const BUILTIN: &[(&str, &str)] = &[
    ("sod", include_str!("../../cases/sod.toml")),
    ("sod-liu", include_str!("../../cases/sod-liu.toml")),
    (
        "water-air-tube",
        include_str!("../../cases/water-air-tube.toml"),
    ),
    ("sedov1d", include_str!("../../cases/sedov1d.toml")),
    ("sedov2d", include_str!("../../cases/sedov2d.toml")),
    ("sedov3d", include_str!("../../cases/sedov3d.toml")),
    (
        "tnt-slab-wall",
        include_str!("../../cases/tnt-slab-wall.toml"),
    ),
    (
        "tnt-slab-free",
        include_str!("../../cases/tnt-slab-free.toml"),
    ),
    (
        "undex-sphere",
        include_str!("../../cases/undex-sphere.toml"),
    ),
    (
        "free-air-sphere",
        include_str!("../../cases/free-air-sphere.toml"),
    ),
    (
        "free-air-octant",
        include_str!("../../cases/free-air-octant.toml"),
    ),
    ("chamber-air", include_str!("../../cases/chamber-air.toml")),
    (
        "chamber-contact",
        include_str!("../../cases/chamber-contact.toml"),
    ),
    ("chamber-gap", include_str!("../../cases/chamber-gap.toml")),
    (
        "chamber3d-air",
        include_str!("../../cases/chamber3d-air.toml"),
    ),
    (
        "chamber3d-contact",
        include_str!("../../cases/chamber3d-contact.toml"),
    ),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::case::CaseSource;

    #[test]
    fn every_builtin_case_parses_and_builds() {
        for (name, _) in BUILTIN {
            let s = CaseSource::resolve(name).unwrap();
            let c = s.parse(&[]).unwrap_or_else(|e| panic!("{name}: {e}"));
            match c.dimension {
                1 => assert!(s.build::<1>(&c).is_ok()),
                2 => assert!(s.build::<2>(&c).is_ok()),
                _ => assert!(s.build::<3>(&c).is_ok()),
            }
        }
    }
}
