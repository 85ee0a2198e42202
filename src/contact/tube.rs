//! The rod's deformed shape as a tube: a capsule of the contact radius about each element's
//! chord (the segment between consecutive centreline points), with bounding boxes.
//!
//! The centreline points are those a solve returns (`Solution::shape`, the element
//! boundaries, base first); the tube is rebuilt from each solution with [`Tube::update`].
//! Contact in the equilibrium acts at these points (the nodes) \[contact.md §1\]; the capsules
//! are what the rod looks like to a collision query, and their boxes cull the obstacles
//! that cannot reach the rod.

use nalgebra::Vector3;

use super::obstacle::{Obstacle, Proximity};

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The corner with the smallest coordinates \[m\].
    pub min: Vector3<f64>,
    /// The corner with the largest coordinates \[m\].
    pub max: Vector3<f64>,
}

impl Aabb {
    /// The box holding the balls of `radius` about `points` (at least one point).
    pub fn around(points: &[Vector3<f64>], radius: f64) -> Self {
        let mut min = Vector3::repeat(f64::INFINITY);
        let mut max = Vector3::repeat(f64::NEG_INFINITY);
        for p in points {
            min = min.inf(p);
            max = max.sup(p);
        }
        Self {
            min: min.add_scalar(-radius),
            max: max.add_scalar(radius),
        }
    }

    /// The box grown by `margin` on every side.
    pub fn loosened(&self, margin: f64) -> Self {
        Self {
            min: self.min.add_scalar(-margin),
            max: self.max.add_scalar(margin),
        }
    }

    /// The smallest box holding both.
    pub fn merged(&self, other: &Aabb) -> Self {
        Self {
            min: self.min.inf(&other.min),
            max: self.max.sup(&other.max),
        }
    }

    /// Whether the boxes overlap (touching counts).
    pub fn intersects(&self, other: &Aabb) -> bool {
        (0..3).all(|i| self.min[i] <= other.max[i] && other.min[i] <= self.max[i])
    }
}

/// One node's view of one obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeProximity {
    /// The node: 0 is the base, n the tip.
    pub node: usize,
    /// The index of the obstacle in the list queried.
    pub obstacle: usize,
    /// g = φ(x_node) − r \[m\]: the gap between the tube's surface and the obstacle
    /// (negative: penetration).
    pub gap: f64,
    /// φ, ∇φ and ∇²φ of the obstacle at the node.
    pub proximity: Proximity,
}

/// The rod as a tube of radius r about its centreline polyline.
#[derive(Clone, Debug, PartialEq)]
pub struct Tube {
    /// The centreline points (n + 1), base first \[m\].
    pub points: Vec<Vector3<f64>>,
    /// r \[m\], the tube's radius: the section's outer radius or a contact radius.
    pub radius: f64,
    /// The box of each element's capsule (n).
    pub element_boxes: Vec<Aabb>,
    /// The box of the whole tube.
    pub bounds: Aabb,
}

impl Tube {
    /// The tube of radius `radius` about `points` (at least two).
    pub fn new(points: Vec<Vector3<f64>>, radius: f64) -> Self {
        let mut tube = Self {
            points: Vec::new(),
            radius,
            element_boxes: Vec::new(),
            bounds: Aabb::around(&[Vector3::zeros()], 0.0),
        };
        tube.update(points);
        tube
    }

    /// Replaces the centreline (after a solve) and recomputes the boxes.
    pub fn update(&mut self, points: Vec<Vector3<f64>>) {
        self.element_boxes = points
            .windows(2)
            .map(|w| Aabb::around(w, self.radius))
            .collect();
        self.bounds = Aabb::around(&points, self.radius);
        self.points = points;
    }

    /// n, the number of elements (capsules).
    pub fn elements(&self) -> usize {
        self.points.len().saturating_sub(1)
    }

    /// The axis of element i's capsule: from node i to node i + 1.
    pub fn capsule(&self, element: usize) -> (Vector3<f64>, Vector3<f64>) {
        (self.points[element], self.points[element + 1])
    }

    /// Every node (but the base, which is held) whose gap to one of `obstacles` is below
    /// `margin`, in node order then obstacle order. Obstacles whose box does not come within
    /// `margin` of the tube's are skipped without looking at the nodes.
    pub fn near(&self, obstacles: &[Obstacle], margin: f64) -> Vec<NodeProximity> {
        let reach = self.bounds.loosened(margin);
        let mut out = Vec::new();
        for (index, ob) in obstacles.iter().enumerate() {
            if ob.aabb().is_some_and(|b| !b.intersects(&reach)) {
                continue;
            }
            for (node, x) in self.points.iter().enumerate().skip(1) {
                let proximity = ob.proximity(x);
                let gap = proximity.distance - self.radius;
                if gap < margin {
                    out.push(NodeProximity {
                        node,
                        obstacle: index,
                        gap,
                        proximity,
                    });
                }
            }
        }
        out.sort_by_key(|c| (c.node, c.obstacle));
        out
    }

    /// The smallest distance between element i's capsule surface and an obstacle,
    /// sampled at `samples` + 1 points along the chord (a check between nodes, where the
    /// equilibrium does not look: an obstacle smaller than an element can pass between
    /// two nodes).
    pub fn element_clearance(&self, element: usize, obstacle: &Obstacle, samples: usize) -> f64 {
        let (a, b) = self.capsule(element);
        (0..=samples.max(1))
            .map(|k| {
                let t = k as f64 / samples.max(1) as f64;
                obstacle.proximity(&(a + (b - a) * t)).distance - self.radius
            })
            .fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight(n: usize, length: f64) -> Vec<Vector3<f64>> {
        (0..=n)
            .map(|i| Vector3::new(0.0, 0.0, length * i as f64 / n as f64))
            .collect()
    }

    #[test]
    fn boxes_hold_the_capsules() {
        let tube = Tube::new(straight(4, 1.0), 0.01);
        assert_eq!(tube.elements(), 4);
        let b = tube.element_boxes[1];
        assert!((b.min - Vector3::new(-0.01, -0.01, 0.24)).norm() < 1e-15);
        assert!((b.max - Vector3::new(0.01, 0.01, 0.51)).norm() < 1e-15);
        assert!((tube.bounds.max.z - 1.01).abs() < 1e-15);
    }

    #[test]
    fn near_finds_the_nodes_within_the_margin_and_skips_far_obstacles() {
        let tube = Tube::new(straight(10, 1.0), 0.01);
        let floor = Obstacle::Plane {
            point: Vector3::new(0.0, 0.0, 0.75),
            normal: -Vector3::z(),
        };
        let far = Obstacle::Sphere {
            center: Vector3::new(5.0, 0.0, 0.0),
            radius: 1.0,
        };
        let near = tube.near(&[far, floor], 0.06);
        // nodes at z = 0.7 (gap 0.04) penetrate from 0.8 on: gaps 0.04, −0.06, … −0.26
        let nodes: Vec<usize> = near.iter().map(|c| c.node).collect();
        assert_eq!(nodes, vec![7, 8, 9, 10]);
        assert!(near.iter().all(|c| c.obstacle == 1));
        assert!((near[0].gap - 0.04).abs() < 1e-12);
        assert!((near[3].gap + 0.26).abs() < 1e-12);
    }

    #[test]
    fn a_small_ball_between_nodes_shows_in_the_element_clearance() {
        let tube = Tube::new(straight(2, 1.0), 0.01);
        let ball = Obstacle::Sphere {
            center: Vector3::new(0.02, 0.0, 0.25),
            radius: 0.015,
        };
        assert!(tube.near(std::slice::from_ref(&ball), 0.0).is_empty());
        assert!((tube.element_clearance(0, &ball, 8) + 0.005).abs() < 1e-12);
    }
}
