//! The parent-child structure of a URDF: root, leaves, the joint path between two links.

use std::collections::BTreeMap;

use super::UrdfError;

/// The parent-child structure of a URDF.
pub(super) struct Tree<'a> {
    pub(super) urdf: &'a urdf_rs::Robot,
    /// Joint whose child is the link.
    parent_joint: BTreeMap<&'a str, &'a urdf_rs::Joint>,
    /// Joints whose parent is the link.
    child_joints: BTreeMap<&'a str, Vec<&'a urdf_rs::Joint>>,
}

impl<'a> Tree<'a> {
    pub(super) fn new(urdf: &'a urdf_rs::Robot) -> Self {
        let mut parent_joint = BTreeMap::new();
        let mut child_joints: BTreeMap<&str, Vec<&urdf_rs::Joint>> = BTreeMap::new();
        for joint in &urdf.joints {
            parent_joint.insert(joint.child.link.as_str(), joint);
            child_joints
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(joint);
        }
        Tree {
            urdf,
            parent_joint,
            child_joints,
        }
    }

    pub(super) fn link_names(&self) -> String {
        let names: Vec<&str> = self.urdf.links.iter().map(|l| l.name.as_str()).collect();
        names.join(", ")
    }

    /// `name` if it is a link, else `MissingLink` as `role`.
    pub(super) fn link(
        &self,
        name: &str,
        role: &'static str,
    ) -> Result<&'a urdf_rs::Link, UrdfError> {
        self.urdf
            .links
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| UrdfError::MissingLink {
                role,
                name: name.into(),
                known: self.link_names(),
            })
    }

    pub(super) fn root(&self) -> Result<String, UrdfError> {
        let roots: Vec<&str> = self
            .urdf
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|n| !self.parent_joint.contains_key(n))
            .collect();
        match roots.as_slice() {
            [root] => Ok((*root).to_string()),
            _ => Err(UrdfError::Roots(roots.join(", "))),
        }
    }

    pub(super) fn children(&self, link: &str) -> &[&'a urdf_rs::Joint] {
        self.child_joints
            .get(link)
            .map(Vec::as_slice)
            .unwrap_or(&[])
    }

    /// Leaves of the subtree below `base`.
    pub(super) fn leaves_below(&self, base: &str) -> Vec<String> {
        let mut leaves = Vec::new();
        let mut stack = vec![base.to_string()];
        while let Some(link) = stack.pop() {
            let children = self.children(&link);
            if children.is_empty() {
                leaves.push(link);
            }
            stack.extend(children.iter().map(|j| j.child.link.clone()));
        }
        leaves.sort();
        leaves
    }

    /// Joints from `base` down to `tip`, base first.
    pub(super) fn path(&self, base: &str, tip: &str) -> Result<Vec<&'a urdf_rs::Joint>, UrdfError> {
        let mut path = Vec::new();
        let mut link = tip;
        while link != base {
            let Some(joint) = self.parent_joint.get(link) else {
                return Err(UrdfError::NotBelow {
                    base: base.into(),
                    tip: tip.into(),
                });
            };
            path.push(*joint);
            link = joint.parent.link.as_str();
        }
        path.reverse();
        Ok(path)
    }
}

/// The only leaf below `base`, or `SeveralLeaves` naming them.
pub(super) fn only_leaf(tree: &Tree, base: &str) -> Result<String, UrdfError> {
    let mut leaves = tree.leaves_below(base);
    if leaves.len() == 1 {
        return Ok(leaves.remove(0));
    }
    Err(UrdfError::SeveralLeaves {
        base: base.into(),
        leaves: leaves.join(", "),
    })
}
