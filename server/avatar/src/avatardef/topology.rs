//! Mesh topology: triangles of the strip, connected parts (arp-format §8.4), link statistics.

use super::model::{AvatarDef, Mesh};
use std::collections::BTreeSet;

/// A front-facing (counter-clockwise) triangle of GL vertex indices.
pub type Triangle = [u32; 3];

/// One connected component of a mesh (eye, teeth, tongue, body, a hair strand…).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Part {
    /// Smallest point index in the part.
    pub first_vertex: u32,
    /// Largest point index in the part.
    pub last_vertex: u32,
    /// Number of points (seam duplicates not counted).
    pub vertex_count: usize,
    /// Number of triangles.
    pub triangle_count: usize,
    /// True when the part's points are exactly `first_vertex..=last_vertex`.
    pub contiguous: bool,
    /// Names of the bones its vertices link to with non-zero weight, sorted.
    pub bones: Vec<String>,
}

/// Counts over one mesh.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct MeshStats {
    /// Real (skinned) vertices, P.
    pub vertices: usize,
    /// Seam duplicates, D.
    pub duplicates: usize,
    /// Non-degenerate triangles of the strip.
    pub triangles: usize,
    /// Connected components.
    pub parts: usize,
    /// Points used by no triangle.
    pub unreferenced_vertices: usize,
    /// Most links on one vertex.
    pub max_links: usize,
    /// `link_histogram[n]` = number of vertices with n links.
    pub link_histogram: Vec<usize>,
    /// Morph targets.
    pub morphs: usize,
}

impl Mesh {
    /// Point index of GL vertex `i` (a duplicate resolves to its source), if in range.
    pub fn point_of(&self, i: u32) -> Option<u32> {
        let p = self.vertices.len();
        let i_us = i as usize;
        if i_us < p {
            Some(i)
        } else {
            self.dup_source.get(i_us - p).copied()
        }
    }

    /// The non-degenerate triangles of the strip, wound counter-clockwise (front-facing):
    /// strip triangle k is `(s[k], s[k+1], s[k+2])` for even k and `(s[k+1], s[k], s[k+2])` for
    /// odd k. Triangles with a repeated index, or whose corners resolve to the same point
    /// (a vertex and its seam duplicate), are zero-area joins between sub-strips and are skipped.
    pub fn triangles(&self) -> Vec<Triangle> {
        let mut out = Vec::with_capacity(self.strip.len().saturating_sub(2));
        for (k, w) in self.strip.windows(3).enumerate() {
            let (a, b, c) = match *w {
                [a, b, c] => (u32::from(a), u32::from(b), u32::from(c)),
                _ => continue,
            };
            let (pa, pb, pc) = (self.point_of(a), self.point_of(b), self.point_of(c));
            if pa.is_none() || pb.is_none() || pc.is_none() || pa == pb || pb == pc || pa == pc {
                continue;
            }
            out.push(if k % 2 == 0 { [a, b, c] } else { [b, a, c] });
        }
        out
    }

    /// Connected components of the triangles over points (duplicates joined to their source),
    /// ordered by first point. Points used by no triangle belong to no part.
    pub fn parts(&self) -> Vec<Part> {
        let p = self.vertices.len();
        let mut uf = UnionFind::new(p);
        let tris = self.triangles();
        let mut used = vec![false; p];
        for t in &tris {
            let pts: Vec<usize> = t
                .iter()
                .filter_map(|&i| self.point_of(i))
                .map(|i| i as usize)
                .collect();
            for &q in &pts {
                if let Some(u) = used.get_mut(q) {
                    *u = true;
                }
            }
            if let [a, b, c] = pts[..] {
                uf.union(a, b);
                uf.union(b, c);
            }
        }
        // Part number of each root, in order of first point.
        let mut part_of_root = vec![usize::MAX; p];
        let mut parts: Vec<Part> = Vec::new();
        let mut bones: Vec<BTreeSet<&str>> = Vec::new();
        for (v, &is_used) in used.iter().enumerate() {
            if !is_used {
                continue;
            }
            let root = uf.find(v);
            let Some(slot) = part_of_root.get_mut(root) else {
                continue;
            };
            if *slot == usize::MAX {
                *slot = parts.len();
                parts.push(Part {
                    first_vertex: v as u32,
                    last_vertex: v as u32,
                    vertex_count: 0,
                    triangle_count: 0,
                    contiguous: true,
                    bones: Vec::new(),
                });
                bones.push(BTreeSet::new());
            }
            let k = *slot;
            if let (Some(part), Some(names)) = (parts.get_mut(k), bones.get_mut(k)) {
                part.last_vertex = v as u32;
                part.vertex_count += 1;
                if let Some(vertex) = self.vertices.get(v) {
                    names.extend(
                        vertex
                            .links
                            .iter()
                            .filter(|l| l.weight != 0.0)
                            .map(|l| l.bone.as_str()),
                    );
                }
            }
        }
        for t in &tris {
            let part = self
                .point_of(t[0])
                .and_then(|q| part_of_root.get(uf.find(q as usize)).copied())
                .and_then(|k| parts.get_mut(k));
            if let Some(part) = part {
                part.triangle_count += 1;
            }
        }
        for (part, names) in parts.iter_mut().zip(bones) {
            part.contiguous =
                (part.last_vertex - part.first_vertex) as usize + 1 == part.vertex_count;
            part.bones = names.into_iter().map(str::to_string).collect();
        }
        parts
    }

    /// `histogram[n]` = number of vertices with exactly n links (length max_links + 1).
    pub fn link_histogram(&self) -> Vec<usize> {
        let mut h = vec![0usize; self.max_links() + 1];
        for v in &self.vertices {
            if let Some(c) = h.get_mut(v.links.len()) {
                *c += 1;
            }
        }
        h
    }

    /// Most links on one vertex (0 for an empty mesh).
    pub fn max_links(&self) -> usize {
        self.vertices
            .iter()
            .map(|v| v.links.len())
            .max()
            .unwrap_or(0)
    }

    /// All counts at once.
    pub fn stats(&self) -> MeshStats {
        let tris = self.triangles();
        let parts = self.parts();
        let referenced: usize = parts.iter().map(|p| p.vertex_count).sum();
        MeshStats {
            vertices: self.vertices.len(),
            duplicates: self.dup_source.len(),
            triangles: tris.len(),
            parts: parts.len(),
            unreferenced_vertices: self.vertices.len() - referenced,
            max_links: self.max_links(),
            link_histogram: self.link_histogram(),
            morphs: self.morphs.len(),
        }
    }
}

impl AvatarDef {
    /// The first mesh (the one the players draw), if any.
    pub fn main_mesh(&self) -> Option<&Mesh> {
        self.meshes.first()
    }
}

/// Disjoint sets with path halving and union by size.
struct UnionFind {
    parent: Vec<usize>,
    size: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while let Some(&p) = self.parent.get(x) {
            if p == x {
                break;
            }
            let gp = self.parent.get(p).copied().unwrap_or(p);
            if let Some(slot) = self.parent.get_mut(x) {
                *slot = gp;
            }
            x = gp;
        }
        x
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        let (sa, sb) = (
            self.size.get(ra).copied().unwrap_or(1),
            self.size.get(rb).copied().unwrap_or(1),
        );
        let (big, small) = if sa >= sb { (ra, rb) } else { (rb, ra) };
        if let Some(slot) = self.parent.get_mut(small) {
            *slot = big;
        }
        if let Some(slot) = self.size.get_mut(big) {
            *slot = sa + sb;
        }
    }
}
