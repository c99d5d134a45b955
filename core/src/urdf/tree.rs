//! Step 1 of loading a URDF: the link tree (names, parent and child joints, one root).

use crate::error::{Error, Result};
use std::collections::{HashMap, HashSet};

/// Link and joint indices by name (into `robot.links`, `robot.joints`); every name appears once.
pub(super) struct Names<'a> {
    /// Link index by name.
    link_idx: HashMap<&'a str, usize>,
    /// Joint index by name.
    joint_idx: HashMap<&'a str, usize>,
}

/// The link tree of a URDF, by index into `robot.links` and `robot.joints`.
pub(super) struct Tree<'a> {
    /// Link index by name.
    pub link_idx: HashMap<&'a str, usize>,
    /// Joint index by name.
    pub joint_idx: HashMap<&'a str, usize>,
    /// Every link name: a joint frame named like a link is skipped (links win).
    pub link_names: HashSet<&'a str>,
    /// Each link's parent joint; `None` for the root only.
    pub parent_joint: Vec<Option<usize>>,
    /// Each link's child joints, in file order.
    pub children: Vec<Vec<usize>>,
    /// Each joint's parent link.
    pub joint_parent: Vec<usize>,
    /// Each joint's child link.
    pub joint_child: Vec<usize>,
    /// The one link without a parent joint.
    pub root: usize,
}

/// The name maps; refuses a link name, then a joint name, given twice ([`Error::DuplicateName`]).
pub(super) fn names(robot: &urdf_rs::Robot) -> Result<Names<'_>> {
    let mut link_idx: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_idx.insert(l.name.as_str(), i).is_some() {
            return Err(Error::DuplicateName { kind: "link", name: l.name.clone() });
        }
    }
    let mut joint_idx: HashMap<&str, usize> = HashMap::new();
    for (i, j) in robot.joints.iter().enumerate() {
        if joint_idx.insert(j.name.as_str(), i).is_some() {
            return Err(Error::DuplicateName { kind: "joint", name: j.name.clone() });
        }
    }
    Ok(Names { link_idx, joint_idx })
}

/// The tree over `names`; refuses, joint by joint in file order, a parent or child link that does not exist
/// ([`Error::UnknownLink`]) and a link that is the child of two joints, then anything but exactly one root
/// link ([`Error::Structure`]).
pub(super) fn tree<'a>(robot: &'a urdf_rs::Robot, names: Names<'a>) -> Result<Tree<'a>> {
    let Names { link_idx, joint_idx } = names;
    let nl = robot.links.len();
    let link_names: HashSet<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    let mut parent_joint: Vec<Option<usize>> = vec![None; nl];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nl];
    let mut joint_parent = Vec::with_capacity(robot.joints.len());
    let mut joint_child = Vec::with_capacity(robot.joints.len());
    for (ji, j) in robot.joints.iter().enumerate() {
        let p =
            *link_idx.get(j.parent.link.as_str()).ok_or_else(|| Error::UnknownLink { link: j.parent.link.clone() })?;
        let c =
            *link_idx.get(j.child.link.as_str()).ok_or_else(|| Error::UnknownLink { link: j.child.link.clone() })?;
        if let Some(other) = parent_joint[c] {
            return Err(Error::Structure {
                message: format!(
                    "link `{}` is the child of both `{}` and `{}`",
                    j.child.link, robot.joints[other].name, j.name
                ),
            });
        }
        parent_joint[c] = Some(ji);
        children[p].push(ji);
        joint_parent.push(p);
        joint_child.push(c);
    }
    let roots: Vec<usize> = (0..nl).filter(|&l| parent_joint[l].is_none()).collect();
    if roots.len() != 1 {
        let names: Vec<&str> = roots.iter().map(|&l| robot.links[l].name.as_str()).collect();
        return Err(Error::Structure {
            message: format!("expected one root link, found {}: {:?}", names.len(), names),
        });
    }
    Ok(Tree { link_idx, joint_idx, link_names, parent_joint, children, joint_parent, joint_child, root: roots[0] })
}

impl Tree<'_> {
    /// The joints from `base` down to `link`, base first; `None` when `link` is not below `base`.
    pub fn path_to(&self, base: usize, link: usize) -> Option<Vec<usize>> {
        let mut path = Vec::new();
        let mut l = link;
        while l != base {
            let ji = self.parent_joint[l]?;
            path.push(ji);
            l = self.joint_parent[ji];
        }
        path.reverse();
        Some(path)
    }

    /// The links below `base` (itself first), depth first, children in file order.
    pub fn subtree(&self, base: usize) -> Vec<usize> {
        let mut order = Vec::new();
        let mut stack = vec![base];
        while let Some(l) = stack.pop() {
            order.push(l);
            for &ji in self.children[l].iter().rev() {
                stack.push(self.joint_child[ji]);
            }
        }
        order
    }
}
