//! Validation of a parsed case, one function per table, in the order the errors are
//! reported (the first failing check is the error): dimension, `[equilibrium]`, geometry,
//! `[domain]`, `[time]`, `[scheme]` (its own [`SchemeParams::check`]),
//! `[smoothing]`, `[particles]`, `[materials]`, `[[regions]]`, `[blast]`, `[[gauges]]`.
//! Also the `[chamber]` table: checked and expanded into the domain, regions and gauges
//! before the rest is validated.
//!
//! [`SchemeParams::check`]: crate::physics::scheme::SchemeParams::check

use crate::engine::boundary::FaceKind;
use crate::physics::detonation::Detonation;
use crate::physics::material::Material;
use crate::physics::scheme::Geometry;
use crate::setup::case::CaseSource;
use crate::setup::error::CaseError;
use crate::setup::schema::{face_axis, face_names, Case, Layout, Region, Shape};

/// The names of the materials, for an "unknown material" message.
fn known(mats: &[Material]) -> String {
    mats.iter()
        .map(|m| m.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

impl CaseSource {
    /// Fills in the domain, regions and gauges of a `[chamber]` case.
    pub(super) fn expand_chamber(&self, c: &mut Case) -> Result<(), CaseError> {
        let Some(spec) = &c.chamber else {
            return Ok(());
        };
        spec.check().map_err(|(k, m)| self.err(k, m))?;
        if !(2..=3).contains(&c.dimension) {
            return Err(self.err(
                "dimension",
                "a [chamber] case is 2D (the paper's square chamber) or 3D (a cube chamber): \
                 expected dimension = 2 or 3",
            ));
        }
        if !c.regions.is_empty() || !c.domain.min.is_empty() || !c.domain.max.is_empty() {
            return Err(self.err(
                "chamber",
                "[chamber] generates the domain and the regions: remove [domain] and [[regions]] \
                 (or [chamber])",
            ));
        }
        let ex = spec.expand(c.dimension);
        c.domain = ex.domain;
        c.regions = ex.regions;
        if c.gauges.is_empty() {
            c.gauges = ex.gauges;
        }
        Ok(())
    }

    /// Checks the whole case; the error is the first failing check.
    pub(super) fn validate(&self, c: &Case) -> Result<(), CaseError> {
        let d = c.dimension;
        // the name becomes file and folder names (`runs/NAME`, `NAME.pvd`): a path, an
        // empty or a hidden name would write outside the output folder or out of sight
        let name_ok = !c.name.is_empty()
            && !c.name.starts_with('.')
            && c.name.len() <= 100
            && c.name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || matches!(ch, '.' | '_' | '-'));
        if !name_ok {
            return Err(self.err(
                "name",
                format!(
                    "expected a name of letters, digits, `.`, `_` and `-` (at most 100, not \
                     starting with `.`; it names the output files), got {:?}",
                    c.name
                ),
            ));
        }
        if !(1..=3).contains(&d) {
            return Err(self.err("dimension", format!("expected 1, 2 or 3, got {d}")));
        }
        if let Some(s) = &c.equilibrium {
            s.check().map_err(|(k, m)| self.err(k, m))?;
        }
        self.check_geometry(c)?;
        self.check_domain(c)?;
        self.check_time(c)?;
        c.scheme
            .check(c.geometry)
            .map_err(|e| self.err(e.key, e.message))?;
        self.check_smoothing(c)?;
        self.check_particles(c)?;
        let mats = self.materials(c)?;
        if c.regions.is_empty() {
            return Err(self.err("regions", "expected at least one [[regions]] table"));
        }
        for (k, r) in c.regions.iter().enumerate() {
            self.check_region(c, k, r, &mats)?;
        }
        self.check_blast(c)?;
        self.check_refine(c)?;
        let seg = c.wall_loads.segment;
        if !(seg >= 0.0 && seg.is_finite()) {
            return Err(self.err(
                "wall_loads.segment",
                format!("expected a length in m, >= 0 (0: a tenth of each wall), got {seg}"),
            ));
        }
        let avg = c.wall_loads.average;
        if !(avg >= 0.0 && avg.is_finite()) {
            return Err(self.err(
                "wall_loads.average",
                format!("expected a time in s, >= 0 (0: no averaging), got {avg}"),
            ));
        }
        self.check_gauges(c, &mats)
    }

    /// `[refine]`: the split ratio, the growth bound, the target spacing, and a case that
    /// can split (a target field, one global step, planar geometry).
    fn check_refine(&self, c: &Case) -> Result<(), CaseError> {
        let r = &c.refine;
        if !(r.ratio > 1.0 && r.ratio.is_finite()) {
            return Err(self.err(
                "refine.ratio",
                format!("expected a volume ratio > 1 (default 2), got {}", r.ratio),
            ));
        }
        if !(r.max_growth >= 1.0 && r.max_growth.is_finite()) {
            return Err(self.err(
                "refine.max_growth",
                format!(
                    "expected a multiple >= 1 of the initial particle count, got {}",
                    r.max_growth
                ),
            ));
        }
        if let Some(w) = r.spacing {
            if !(w > 0.0 && w.is_finite()) {
                return Err(self.err(
                    "refine.spacing",
                    format!("expected a positive spacing in m, got {w}"),
                ));
            }
        }
        if !r.split {
            return Ok(());
        }
        if c.geometry != crate::physics::scheme::Geometry::Planar {
            return Err(self.err(
                "refine.split",
                "splitting needs planar geometry (a quasi-1D particle stands for a shell)",
            ));
        }
        if c.time.levels > 0 {
            return Err(self.err(
                "refine.split",
                "splitting needs one global time step (time.levels = 0)",
            ));
        }
        if crate::setup::build::resolution(c).is_none() {
            return Err(self.err(
                "refine.split",
                "no target volume: give refine.spacing, a graded layout, or one spacing for \
                 every lattice region",
            ));
        }
        Ok(())
    }

    /// A vector of `d` finite components.
    fn check_vector(&self, d: usize, key: &str, v: &[f64]) -> Result<(), CaseError> {
        if v.len() != d {
            return Err(self.err(
                key,
                format!("expected {d} components (dimension {d}), got {}", v.len()),
            ));
        }
        if v.iter().any(|a| !a.is_finite()) {
            return Err(self.err(key, "expected finite numbers"));
        }
        Ok(())
    }

    /// `geometry`: cylindrical and spherical symmetry are 1D, with x a radius.
    fn check_geometry(&self, c: &Case) -> Result<(), CaseError> {
        if c.geometry != Geometry::Planar {
            if c.dimension != 1 {
                return Err(self.err(
                    "geometry",
                    "cylindrical and spherical symmetry are quasi-1D: expected dimension = 1",
                ));
            }
            if c.domain.min.first().is_some_and(|&m| m < 0.0) {
                return Err(self.err(
                    "domain.min",
                    "with cylindrical or spherical geometry x is a radius: expected min >= 0",
                ));
            }
        }
        Ok(())
    }

    /// `[domain]`: the box and the names of its faces.
    fn check_domain(&self, c: &Case) -> Result<(), CaseError> {
        let d = c.dimension;
        self.check_vector(d, "domain.min", &c.domain.min)?;
        self.check_vector(d, "domain.max", &c.domain.max)?;
        for k in 0..d {
            if c.domain.max[k] <= c.domain.min[k] {
                return Err(self.err("domain.max", "expected max > min on every axis"));
            }
        }
        for (face, _) in c.domain.faces.iter() {
            if face_axis(face, d).is_none() {
                return Err(self.err(
                    "domain.faces",
                    format!(
                        "unknown face `{face}`, expected one of {}",
                        face_names(d).join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `[time]`.
    fn check_time(&self, c: &Case) -> Result<(), CaseError> {
        let t = &c.time;
        if !(t.end > 0.0 && t.end.is_finite()) {
            return Err(self.err(
                "time.end",
                format!("expected a positive end time in s, got {}", t.end),
            ));
        }
        if !(t.density_change >= 0.0 && t.density_change < 1.0) {
            return Err(self.err(
                "time.density_change",
                format!("expected a fraction in [0, 1), got {}", t.density_change),
            ));
        }
        if t.output_times.iter().any(|&x| !(x >= 0.0 && x.is_finite())) {
            return Err(self.err("time.output_times", "expected times >= 0 in s"));
        }
        if !(t.dt_max >= 0.0) {
            return Err(self.err(
                "time.dt_max",
                format!(
                    "expected a largest step >= 0 in s (0: none), got {}",
                    t.dt_max
                ),
            ));
        }
        if t.max_steps == 0 {
            return Err(self.err("time.max_steps", "expected at least 1 step"));
        }
        if !(t.output_every >= 0.0) {
            return Err(self.err("time.output_every", "expected a non-negative interval in s"));
        }
        if !(t.courant > 0.0 && t.courant <= 1.0) {
            return Err(self.err(
                "time.courant",
                format!("expected 0 < courant <= 1, got {}", t.courant),
            ));
        }
        if t.levels != 0 && !(3..=30).contains(&t.levels) {
            return Err(self.err(
                "time.levels",
                format!(
                    "expected 0 (one global step) or 3 to 30 levels of individual steps, got {}",
                    t.levels
                ),
            ));
        }
        if t.levels > 0 {
            if c.scheme.kind == crate::physics::scheme::SchemeKind::Riemann {
                return Err(self.err(
                    "time.levels",
                    "individual time steps are not available with scheme.kind = \"riemann\" \
                     (its gradients need every neighbour evaluated together); use levels = 0",
                ));
            }
            if c.smoothing.mode == crate::engine::smoothing::SmoothingMode::Density {
                return Err(self.err(
                    "time.levels",
                    "individual time steps are not available with smoothing.mode = \"density\" \
                     (h from a summation density over every particle); use levels = 0",
                ));
            }
        }
        Ok(())
    }

    /// `[smoothing]`.
    fn check_smoothing(&self, c: &Case) -> Result<(), CaseError> {
        let sm = &c.smoothing;
        if !(sm.shrink > 0.0 && sm.shrink <= 1.0 && sm.grow >= 1.0 && sm.tolerance >= 0.0) {
            return Err(self.err(
                "smoothing",
                "expected 0 < shrink <= 1 <= grow and tolerance >= 0",
            ));
        }
        if sm.neighbours.is_some_and(|n| n < 2) {
            return Err(self.err(
                "smoothing.neighbours",
                format!(
                    "expected a neighbour count >= 2 (self included; leave the key out for the \
                     defaults 5, 21, 81), got {}",
                    sm.neighbours.unwrap_or(0)
                ),
            ));
        }
        if sm.max_iterations == 0 {
            return Err(self.err("smoothing.max_iterations", "expected at least 1 iteration"));
        }
        for (k, v) in [("smoothing.h_min", sm.h_min), ("smoothing.h_max", sm.h_max)] {
            if !(v >= 0.0) {
                return Err(self.err(
                    k,
                    format!("expected a length >= 0 in m (0: no bound), got {v}"),
                ));
            }
        }
        if sm.h_max > 0.0 && sm.h_min > sm.h_max {
            return Err(self.err(
                "smoothing.h_min",
                format!(
                    "expected h_min <= h_max, got {} > {} (m)",
                    sm.h_min, sm.h_max
                ),
            ));
        }
        Ok(())
    }

    /// `[particles]`: `n` or `spacing`, not both.
    fn check_particles(&self, c: &Case) -> Result<(), CaseError> {
        match (c.particles.n, c.particles.spacing) {
            (Some(_), Some(_)) => {
                return Err(self.err("particles", "give either `n` or `spacing`, not both"));
            }
            (Some(0), _) => {
                return Err(self.err("particles.n", "expected a positive particle count"))
            }
            (_, Some(sp)) if !(sp > 0.0) => {
                return Err(self.err(
                    "particles.spacing",
                    format!("expected a positive spacing in m, got {sp}"),
                ));
            }
            _ => {}
        }
        let a = c.particles.perturbation;
        if !(0.0..=0.01).contains(&a) {
            return Err(self.err(
                "particles.perturbation",
                format!("expected a relative amplitude in [0, 0.01], got {a}"),
            ));
        }
        Ok(())
    }

    /// Region `k` of `[[regions]]`: material, shape, initial state, layout, initiation,
    /// smoothing length, and that its spacing and density can be found.
    fn check_region(
        &self,
        c: &Case,
        k: usize,
        r: &Region,
        mats: &[Material],
    ) -> Result<(), CaseError> {
        let key = |f: &str| format!("regions[{k}].{f}");
        if !mats.iter().any(|m| m.name == r.material) {
            return Err(self.err(
                &key("material"),
                format!("unknown material `{}`; known: {}", r.material, known(mats)),
            ));
        }
        self.check_shape(c, k, r)?;
        self.check_state(c.dimension, k, r)?;
        self.check_layout(c.dimension, k, r)?;
        if let Some(Detonation::Programmed { point, velocity }) = &r.detonation {
            self.check_vector(c.dimension, &key("detonation.point"), point)?;
            if let Some(v) = velocity {
                if !(*v > 0.0 && v.is_finite()) {
                    return Err(self.err(
                        &key("detonation.velocity"),
                        format!("expected a positive velocity in m/s, got {v}"),
                    ));
                }
            }
        }
        if let Some(h) = r.h {
            if !(h > 0.0 && h.is_finite()) {
                return Err(self.err(
                    &key("h"),
                    format!("expected a positive smoothing length in m, got {h}"),
                ));
            }
        }
        if matches!(r.layout, Layout::Lattice)
            && r.spacing.is_none()
            && c.particles.n.is_none()
            && c.particles.spacing.is_none()
        {
            return Err(self.err(
                &key("spacing"),
                "no spacing: give `spacing` here, or particles.n / particles.spacing",
            ));
        }
        let mat = mats.iter().find(|m| m.name == r.material).unwrap();
        if r.p.is_none() && r.e.is_none() && mat.e0.is_none() {
            return Err(self.err(
                &key("p"),
                format!(
                    "region `{}` gives neither `p` (Pa) nor `e` (J/kg), and material `{}` has \
                     no default energy `e0`: give one",
                    r.name, mat.name
                ),
            ));
        }
        if r.rho.is_none() && mat.rho0.is_none() {
            return Err(self.err(
                &key("rho"),
                format!(
                    "material `{}` has no reference density; give `rho`",
                    mat.name
                ),
            ));
        }
        Ok(())
    }

    /// The shape of region `k`: its vectors, its sizes, and that it lies in the domain.
    fn check_shape(&self, c: &Case, k: usize, r: &Region) -> Result<(), CaseError> {
        let d = c.dimension;
        let key = |f: &str| format!("regions[{k}].{f}");
        for (n, v) in r.shape.vectors() {
            self.check_vector(d, &key(&format!("shape.{n}")), v)?;
        }
        match &r.shape {
            Shape::Box { min, max } => {
                if min.iter().zip(max).any(|(a, b)| b <= a) {
                    return Err(self.err(&key("shape.max"), "expected max > min on every axis"));
                }
            }
            Shape::Sphere { radius, .. } => {
                if !(*radius > 0.0) {
                    return Err(self.err(&key("shape.radius"), "expected a positive radius in m"));
                }
            }
            Shape::Shell { inner, outer, .. } => {
                if !(*inner >= 0.0 && outer > inner) {
                    return Err(self.err(&key("shape.outer"), "expected 0 <= inner < outer (m)"));
                }
            }
        }
        let (lo, hi) = r.shape.bounds();
        let tol = 1e-9
            * (0..d)
                .map(|a| c.domain.max[a] - c.domain.min[a])
                .fold(0.0, f64::max);
        // a region may reach through a symmetry face when it is its own mirror image there
        // (a sphere centred on the planes of an octant: it is cut, the mirror holding the
        // rest); any other face bounds it, and so does a symmetry face for a shape that the
        // mirror would not reproduce (a box too long: a typo, not a design)
        let mirrored = |a: usize, upper: bool| {
            let side = if upper { "max" } else { "min" };
            let name = format!("{}_{side}", ["x", "y", "z"][a]);
            let q = if upper {
                c.domain.max[a]
            } else {
                c.domain.min[a]
            };
            let centre = match &r.shape {
                Shape::Box { min, max } => 0.5 * (min[a] + max[a]),
                Shape::Sphere { center, .. } | Shape::Shell { center, .. } => center[a],
            };
            c.domain.faces.get(&name) == Some(&FaceKind::Symmetry) && (centre - q).abs() <= tol
        };
        for a in 0..d {
            let below = lo[a] < c.domain.min[a] - tol && !mirrored(a, false);
            let above = hi[a] > c.domain.max[a] + tol && !mirrored(a, true);
            let apart = hi[a] <= c.domain.min[a] || lo[a] >= c.domain.max[a];
            if below || above || apart {
                return Err(self.err(
                    &key("shape"),
                    format!(
                        "region `{}` lies outside the domain on axis {a} (it may reach \
                         through a symmetry face only when centred on it)",
                        r.name
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The initial state of region `k`: density, `p` or `e`, velocity.
    fn check_state(&self, d: usize, k: usize, r: &Region) -> Result<(), CaseError> {
        let key = |f: &str| format!("regions[{k}].{f}");
        if let Some(rho) = r.rho {
            if !(rho > 0.0 && rho.is_finite()) {
                return Err(self.err(
                    &key("rho"),
                    format!("expected a positive density in kg/m^3, got {rho}"),
                ));
            }
        }
        if r.p.is_some() && r.e.is_some() {
            return Err(self.err(&key("p"), "give either `p` or `e`, not both"));
        }
        if let Some(e) = r.e {
            if !(e >= 0.0 && e.is_finite()) {
                return Err(self.err(
                    &key("e"),
                    format!("expected a non-negative energy in J/kg, got {e}"),
                ));
            }
        }
        if let Some(v) = &r.velocity {
            self.check_vector(d, &key("velocity"), v)?;
        }
        Ok(())
    }

    /// The keys a stretched and a graded layout of region `k` share: a finite origin of
    /// `d` components, a positive spacing, finite breaks.
    fn check_grid(
        &self,
        d: usize,
        k: usize,
        origin: &[f64],
        spacing: f64,
        breaks: &[f64],
    ) -> Result<(), CaseError> {
        let key = |f: &str| format!("regions[{k}].{f}");
        if breaks.iter().any(|b| !b.is_finite()) {
            return Err(self.err(&key("layout.breaks"), "expected finite numbers (m)"));
        }
        self.check_vector(d, &key("layout.origin"), origin)?;
        if !(spacing > 0.0 && spacing.is_finite()) {
            return Err(self.err(
                &key("layout.spacing"),
                format!("expected a positive spacing in m, got {spacing}"),
            ));
        }
        Ok(())
    }

    /// The layout of region `k`: its own spacing and a stretched or graded grid's keys.
    fn check_layout(&self, d: usize, k: usize, r: &Region) -> Result<(), CaseError> {
        let key = |f: &str| format!("regions[{k}].{f}");
        if let Some(sp) = r.spacing {
            if !(sp > 0.0 && sp.is_finite()) {
                return Err(self.err(
                    &key("spacing"),
                    format!("expected a positive spacing in m, got {sp}"),
                ));
            }
        }
        match &r.layout {
            Layout::Lattice => {}
            Layout::Stretched {
                origin,
                spacing,
                factor,
                breaks,
            } => {
                self.check_grid(d, k, origin, *spacing, breaks)?;
                if !(*factor >= 1.0 && *factor <= 2.0) {
                    return Err(self.err(
                        &key("layout.factor"),
                        format!("expected a growth factor in [1, 2], got {factor}"),
                    ));
                }
            }
            Layout::Graded {
                origin,
                spacing,
                core,
                outer,
                outer_spacing,
                breaks,
            } => {
                self.check_grid(d, k, origin, *spacing, breaks)?;
                if !(*outer_spacing >= *spacing && outer_spacing.is_finite()) {
                    return Err(self.err(
                        &key("layout.outer_spacing"),
                        format!(
                            "expected a spacing in m at least layout.spacing ({spacing}), got \
                             {outer_spacing}"
                        ),
                    ));
                }
                if !(*core >= 0.0 && core.is_finite()) {
                    return Err(self.err(
                        &key("layout.core"),
                        format!("expected a radius >= 0 in m, got {core}"),
                    ));
                }
                if !(*outer >= *core && outer.is_finite()) {
                    return Err(self.err(
                        &key("layout.outer"),
                        format!(
                            "expected a radius in m at least layout.core ({core}), got {outer}"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// `[blast]`.
    fn check_blast(&self, c: &Case) -> Result<(), CaseError> {
        if let Some(b) = &c.blast {
            self.check_vector(c.dimension, "blast.center", &b.center)?;
            if !(b.energy >= 0.0 && b.radius > 0.0) {
                return Err(self.err("blast", "expected energy >= 0 (J) and radius > 0 (m)"));
            }
        }
        Ok(())
    }

    /// `[[gauges]]`: position, a name that can head a CSV column, known materials.
    fn check_gauges(&self, c: &Case, mats: &[Material]) -> Result<(), CaseError> {
        for (k, g) in c.gauges.iter().enumerate() {
            self.check_vector(c.dimension, &format!("gauges[{k}].position"), &g.position)?;
            if g.name.is_empty() || g.name.contains([',', '"', '\n']) {
                return Err(self.err(
                    &format!("gauges[{k}].name"),
                    format!(
                        "expected a non-empty name without commas or quotes (it heads a CSV column), got {:?}",
                        g.name
                    ),
                ));
            }
            if let Some(bad) = g
                .materials
                .iter()
                .find(|n| !mats.iter().any(|m| &m.name == *n))
            {
                return Err(self.err(
                    &format!("gauges[{k}].materials"),
                    format!("unknown material `{bad}`; known: {}", known(mats)),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::setup::case::CaseSource;
    use crate::setup::tests::src;

    /// The options removed on 2026-12-21 (issue 13) are unknown keys now: a case that
    /// still names one is refused with the key, not run with a different scheme.
    #[test]
    fn removed_options_are_refused_by_name() {
        let s = CaseSource::resolve("chamber-air").unwrap();
        for o in [
            "smoothing.volume_floor=true",
            "scheme.continuity=mixed",
            "scheme.momentum=symmetric",
            "scheme.energy=own_pressure",
            "scheme.pair_kernel=max_h",
            "scheme.conductivity=1",
        ] {
            let e = s.parse(&[o.into()]).unwrap_err();
            let key = o.split('=').next().unwrap();
            // the first unknown part of the key: the table (`refine`) or the field
            let (table, leaf) = key.split_once('.').unwrap();
            let m = e.to_string();
            assert!(
                m.contains(&format!("`{leaf}`")) || m.contains(&format!("`{table}`")),
                "{o}: {m}"
            );
        }
        for bad in ["hybrid", "number"] {
            let e = s.parse(&[format!("scheme.density={bad}")]).unwrap_err();
            assert!(e.to_string().contains("density"), "{e}");
        }
        // splitting needs a target volume: the paper's grid has none, the graded layout one
        let e = s.parse(&["refine.split=true".into()]).unwrap_err();
        assert_eq!(e.key, "refine.split", "{e}");
        let graded = [
            "refine.split=true".into(),
            "chamber.layout=graded".into(),
            "chamber.charge_refine=1".into(),
        ];
        assert!(s.parse(&graded).is_ok());
        for (o, key) in [
            ("refine.ratio=1", "refine.ratio"),
            ("refine.max_growth=0.5", "refine.max_growth"),
            ("refine.spacing=-1", "refine.spacing"),
        ] {
            let e = s.parse(&[o.into()]).unwrap_err();
            assert_eq!(e.key, key, "{e}");
        }
    }

    #[test]
    fn riemann_scheme_takes_continuity_or_gas_number_density() {
        // free-air-sphere: the Riemann scheme in quasi-1D spherical geometry
        let s = CaseSource::resolve("free-air-sphere").unwrap();
        assert!(s.parse(&[]).is_ok());
        assert!(s.parse(&["scheme.density=gas_number".into()]).is_ok());
        let e = s.parse(&["scheme.density=summation".into()]).unwrap_err();
        assert_eq!(e.key, "scheme.density", "{e}");
    }

    #[test]
    fn riemann_scheme_refuses_the_paper_schemes_options() {
        let s = CaseSource::resolve("chamber-air").unwrap();
        assert!(s.parse(&[]).is_ok());
        for (key, value) in [("alpha", "0.5"), ("beta", "2"), ("eta", "0.2")] {
            let e = s.parse(&[format!("scheme.{key}={value}")]).unwrap_err();
            assert_eq!(e.key, format!("scheme.{key}"), "{e}");
            assert!(e.message.contains("paper"), "{e}");
        }
        // the paper's scheme takes them
        let paper = |o: &str| {
            s.parse(&[
                "scheme.kind=paper".into(),
                "scheme.density=continuity".into(),
                o.into(),
            ])
        };
        assert!(paper("scheme.alpha=0.5").is_ok());
        // and refuses the Riemann scheme's, and its density
        for (key, value) in [
            ("limiter", "minmod"),
            ("shock_slope", "1"),
            ("density", "gas_number"),
        ] {
            let e = paper(&format!("scheme.{key}={value}")).unwrap_err();
            assert_eq!(e.key, format!("scheme.{key}"), "{e}");
        }
    }

    #[test]
    fn perturbation_amplitude_is_checked() {
        let s = CaseSource::resolve("sod").unwrap();
        assert!(s.parse(&["particles.perturbation=1e-12".into()]).is_ok());
        for bad in ["0.5", "-1e-12", "nan"] {
            let e = s
                .parse(&[format!("particles.perturbation={bad}")])
                .unwrap_err();
            assert_eq!(e.key, "particles.perturbation", "{e}");
        }
    }

    #[test]
    fn region_outside_domain_is_rejected() {
        let base = CaseSource::resolve("sod").unwrap().text;
        let bad = base.replacen("max = [0.5]", "max = [1.5]", 1);
        let e = src(&bad).parse(&[]).unwrap_err();
        assert!(e.key.starts_with("regions[0].shape"), "{e}");
    }

    /// A sphere centred on the symmetry planes of an octant reaches through them (the
    /// mirrors hold the rest): accepted, and built as the octant of the sphere, its mass
    /// 1/8 of the whole within the lattice's error (the 1 kg charge of `free-air-octant`
    /// at 2.5 mm: 0.6 %). Through an open face it is refused, and so is a sphere off the
    /// plane.
    #[test]
    fn a_region_may_reach_through_a_symmetry_face_only() {
        let s = CaseSource::resolve("free-air-octant").unwrap();
        let c = s.parse(&[]).unwrap();
        let b = s.build::<3>(&c).unwrap();
        let p = &b.sim.particles;
        let tnt = b
            .sim
            .materials
            .iter()
            .position(|m| m.name == "tnt")
            .unwrap() as u16;
        let m: f64 = (0..p.n_real)
            .filter(|&i| p.mat[i] == tnt)
            .map(|i| p.m[i])
            .sum();
        let r: f64 = 0.052716;
        let eighth = 1630.0 * std::f64::consts::PI / 6.0 * r.powi(3);
        assert!((m / eighth - 1.0).abs() < 0.01, "{m} vs {eighth}");
        assert!((0..p.n_real).all(|i| p.x[i].iter().all(|&x| x > 0.0)));
        let open = s.text.replacen("x_min = \"symmetry\", ", "", 1);
        let e = src(&open).parse(&[]).unwrap_err();
        assert!(e.key.starts_with("regions[0].shape"), "{e}");
        assert!(e.message.contains("symmetry face"), "{e}");
        let off = s
            .text
            .replacen("center = [0.0, 0.0, 0.0]", "center = [0.01, 0.0, 0.0]", 1);
        let e = src(&off).parse(&[]).unwrap_err();
        assert!(e.key.starts_with("regions[0].shape"), "{e}");
    }
}
