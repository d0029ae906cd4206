//! The properties of each generated mk, as GenCase records them in the processed case
//! (`<execution><particles>`): a `property` attribute on every particle block that has one, and a
//! `<properties>` section of `<link mk>` entries and the definitions they use. DualSPHysics reads
//! this section, not the definition's, for DEM materials and multiphase constants.
//!
//! The rule, from DualSPHysics' `JSpaceProperties` (`FilterMk`) and checked against the 29
//! GenCase v5.0 reference cases that have properties (`tests/gencase_properties.rs`):
//! - an mk's properties are those of every `<link>` that selects it (`mkbound`, `mkfluid` or
//!   absolute `mk`) and the `property` of its `<floating>` body, without repeats, sorted by name
//!   (byte order) and joined by `+`: CaseDEMInteraction_LiquidGas's floating `hard-wood` with
//!   the link `water + hard-wood` is `hard-wood+water`;
//! - mks with the same list share one link, `mk="10-14,20"`, in the order of their first mk;
//! - the definitions written are those some mk uses, in load order (the section's
//!   `<property>` and `<propertyfile>` children in document order).

use super::processed::{BlockKind, ParticleBlock};
use super::sections::{split_names, Floatings, Properties, Property, Target};

/// The properties of the generated mks.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MkProperties {
    /// Per block (in the order given), its properties joined by `+`, or `None`.
    pub per_block: Vec<Option<String>>,
    /// The global mks (ascending) sharing one property list, and that list, in the order of
    /// their first mk.
    pub links: Vec<(Vec<u32>, String)>,
    /// The definitions some mk uses, in load order.
    pub definitions: Vec<Property>,
}

impl MkProperties {
    /// Resolves the properties of `blocks` from the definition's links and floating bodies.
    pub fn resolve(props: &Properties, floatings: &Floatings, blocks: &[ParticleBlock]) -> Self {
        let per_block: Vec<Option<String>> = blocks
            .iter()
            .map(|b| {
                let mut names = names_of(props, floatings, b);
                names.sort();
                names.dedup();
                (!names.is_empty()).then(|| names.join("+"))
            })
            .collect();
        let mut order: Vec<usize> = (0..blocks.len()).collect();
        order.sort_by_key(|&i| blocks[i].mk);
        let mut links: Vec<(Vec<u32>, String)> = Vec::new();
        for i in order {
            let Some(list) = &per_block[i] else {
                continue;
            };
            match links.iter_mut().find(|(_, l)| l == list) {
                Some((mks, _)) => mks.push(blocks[i].mk),
                None => links.push((vec![blocks[i].mk], list.clone())),
            }
        }
        let used: Vec<&str> = links.iter().flat_map(|(_, l)| l.split('+')).collect();
        let definitions = props
            .properties
            .iter()
            .filter(|p| used.iter().any(|u| u.eq_ignore_ascii_case(&p.name)))
            .cloned()
            .collect();
        Self {
            per_block,
            links,
            definitions,
        }
    }
}

/// The property names given to block `b` by the links and by its floating body, in any order.
fn names_of(props: &Properties, floatings: &Floatings, b: &ParticleBlock) -> Vec<String> {
    let bound = b.kind != BlockKind::Fluid;
    let mut names = Vec::new();
    for link in &props.links {
        let selected = match &link.target {
            Target::Bound(l) => bound && l.contains(&b.mk_local),
            Target::Fluid(l) => !bound && l.contains(&b.mk_local),
            Target::Mk(l) => l.contains(&b.mk),
        };
        if selected {
            names.extend(link.properties.iter().cloned());
        }
    }
    if bound {
        for body in floatings
            .bodies
            .iter()
            .filter(|f| f.mkbound.contains(&b.mk_local))
        {
            names.extend(
                body.property
                    .as_deref()
                    .map(split_names)
                    .unwrap_or_default(),
            );
        }
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::sections::{Floating, FloatingMass, PropertyLink};

    fn block(kind: BlockKind, mk_local: u32, mk: u32) -> ParticleBlock {
        ParticleBlock {
            kind,
            mk_local,
            mk,
            begin: 0,
            count: 1,
            refmotion: None,
            floating: None,
        }
    }

    fn def(name: &str) -> Property {
        Property {
            name: name.to_string(),
            attrs: Vec::new(),
            values: Vec::new(),
        }
    }

    #[test]
    fn links_and_floating_properties_merge_sorted_and_group_by_list() {
        let props = Properties {
            links: vec![
                PropertyLink {
                    target: Target::Bound(vec![0]),
                    properties: vec!["steel".into(), "userdef01".into()],
                },
                PropertyLink {
                    target: Target::Bound(vec![51, 52]),
                    properties: vec!["water".into(), "hard-wood".into()],
                },
                PropertyLink {
                    target: Target::Fluid(vec![0]),
                    properties: vec!["water".into()],
                },
            ],
            files: Vec::new(),
            properties: ["hard-wood", "steel", "pvc", "userdef01", "water"]
                .map(def)
                .to_vec(),
            unread_files: false,
        };
        let body = Floating {
            mkbound: vec![51, 52, 53],
            mass: FloatingMass::RhopBody(500.0),
            masspart: None,
            center: None,
            inertia: None,
            translation_dof: [true; 3],
            rotation_dof: [true; 3],
            linear_velini: None,
            angular_velini: None,
            linear_vel: None,
            angular_vel: None,
            linear_force: None,
            angular_force: None,
            property: Some("hard-wood".into()),
        };
        let floatings = Floatings { bodies: vec![body] };
        let blocks = [
            block(BlockKind::Fixed, 0, 10),
            block(BlockKind::Floating, 51, 61),
            block(BlockKind::Floating, 52, 62),
            block(BlockKind::Floating, 53, 63),
            block(BlockKind::Fluid, 0, 1),
        ];
        let r = MkProperties::resolve(&props, &floatings, &blocks);
        assert_eq!(
            r.per_block,
            [
                Some("steel+userdef01"),
                Some("hard-wood+water"),
                Some("hard-wood+water"),
                Some("hard-wood"),
                Some("water")
            ]
            .map(|s| s.map(String::from))
        );
        let links: Vec<(Vec<u32>, &str)> = r
            .links
            .iter()
            .map(|(m, l)| (m.clone(), l.as_str()))
            .collect();
        assert_eq!(
            links,
            [
                (vec![1], "water"),
                (vec![10], "steel+userdef01"),
                (vec![61, 62], "hard-wood+water"),
                (vec![63], "hard-wood"),
            ]
        );
        let names: Vec<&str> = r.definitions.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["hard-wood", "steel", "userdef01", "water"]);
    }
}
