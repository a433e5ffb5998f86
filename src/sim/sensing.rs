//! What the robot's sensors read in the simulated world: the sonar ring as exact cone queries,
//! the target sensor, the odometer; and the true clearance the metrics use.

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::prelude::*;

use super::{OBSTACLES, ROBOT, Simulation, sonar};
use crate::geometry::wrap_angle;
use crate::robot::ROBOT_RADIUS;
use crate::robot::{Sensors, SonarGroups, TargetReading};

impl Simulation {
    /// What robot `i`'s sonars see: obstacles, movers and the other robots, not itself.
    fn sonar_filter(&self, i: usize) -> QueryFilter<'_> {
        QueryFilter::default()
            .groups(InteractionGroups::new(ROBOT, OBSTACLES, InteractionTestMode::And))
            .exclude_rigid_body(self.robots[i].chassis)
    }

    /// Calls `f` with every collider robot `i`'s sonars can see whose bounding box meets
    /// `aabb`. Rapier's scene-query tree is built by the first physics step; before it, every
    /// collider is tested directly (same answers, only slower).
    fn for_each_visible(&self, i: usize, aabb: Aabb, mut f: impl FnMut(ColliderHandle, &Collider)) {
        if self.step > 0 {
            let query = self.physics.query_pipeline_with_filter(self.sonar_filter(i));
            query.intersect_aabb_conservative(aabb).for_each(|(h, c)| f(h, c));
        } else {
            let filter = self.sonar_filter(i);
            for (h, c) in self.physics.colliders.iter() {
                if filter.test(&self.physics.bodies, h, c) && c.compute_aabb().intersects(&aabb) {
                    f(h, c);
                }
            }
        }
    }

    /// What ideal sensors would read now: exact distances, odometry and target sensor.
    pub fn sense(&self) -> Sensors {
        self.sense_of(0)
    }

    /// What robot `i`'s ideal sensors would read now.
    pub fn sense_of(&self, i: usize) -> Sensors {
        self.sense_with(i, None)
    }

    /// What robot `i`'s sensors report now: the readings with the episode's noise model, drawn
    /// from its own seeded generator (the exact readings when there is none).
    pub(super) fn read_sensors(&mut self, i: usize) -> Sensors {
        let exact = self.sense_with(i, self.robots[i].noise.specular_cos());
        let time = self.time;
        self.robots[i].noise.corrupt(exact, time)
    }

    /// Exact readings; with `specular_cos`, flat surfaces met at a larger incidence are not heard.
    fn sense_with(&self, i: usize, specular_cos: Option<f32>) -> Sensors {
        let body = &self.physics.bodies[self.robots[i].chassis];
        let rays = sonar::sonar_rays(body.translation(), body.rotation().angle());
        let sectors = rays.map(|ray| sonar::sector_aabb(&ray));
        // One broad-phase query for the whole ring instead of one per sonar: each sonar takes the
        // candidates whose box meets its sector's, in the query's order. A collider outside a
        // sector's box has no point in that cone within range, so the readings are unchanged.
        let ring = sectors[1..].iter().fold(sectors[0], |a, b| a.merged(b));
        let mut candidates: Vec<(Aabb, ColliderHandle)> = Vec::new();
        self.for_each_visible(i, ring, |h, c| candidates.push((c.compute_aabb(), h)));
        let sonar = std::array::from_fn(|i| {
            let mut reading = sonar::Reading::new(specular_cos);
            for (aabb, h) in &candidates {
                if aabb.intersects(&sectors[i]) && rays[i].may_see(aabb) {
                    reading.add(&rays[i], &self.physics.colliders[*h]);
                }
            }
            reading.distance()
        });
        let r = self.robot_of(i);
        let t = self.target_of(i);
        let (dx, dy) = (t.x - r.position.x, t.y - r.position.y);
        let bearing = wrap_angle(dy.atan2(dx) - r.heading);
        Sensors {
            sonar,
            groups: SonarGroups::from_readings(&sonar),
            target: TargetReading { distance: dx.hypot(dy), bearing },
            odometry: self.odometry_of(i),
        }
    }

    /// Distance between the robot's disc and the nearest obstacle or mover, m (negative when
    /// overlapping). Looks as far as the sonar range around the robot, and reports infinity when
    /// nothing is that close.
    pub fn clearance(&self) -> f64 {
        self.clearance_of(0)
    }

    /// Robot `i`'s clearance (other robots count as obstacles).
    pub fn clearance_of(&self, i: usize) -> f64 {
        self.clearance_near(i, sonar::MAX_RANGE)
    }

    /// The clearance, looking first only as far as `guess` (a clearance expected nearby, e.g.
    /// last step's): exact all the same, and much cheaper among many obstacles.
    pub(super) fn clearance_near(&self, i: usize, guess: f64) -> f64 {
        let full = sonar::MAX_RANGE + ROBOT_RADIUS;
        let reach = (guess + ROBOT_RADIUS + 0.05).clamp(ROBOT_RADIUS, full);
        let nearest = self.nearest_within(i, reach);
        // Anything within `reach` of the centre overlaps the query box, so a nearest one found
        // within `reach` is the nearest of all; otherwise look as far as the sonars do.
        let nearest = if nearest <= reach || reach >= full { nearest } else { self.nearest_within(i, full) };
        nearest - ROBOT_RADIUS
    }

    /// Distance from the robot's centre to the nearest obstacle or mover whose bounding box
    /// overlaps the square of half-side `reach` around it (infinity if none).
    fn nearest_within(&self, i: usize, reach: f64) -> f64 {
        let c = self.physics.bodies[self.robots[i].chassis].translation();
        let r = reach as Real;
        let aabb = Aabb::new(c - Vector::splat(r), c + Vector::splat(r));
        let mut nearest = f64::INFINITY;
        self.for_each_visible(i, aabb, |_, co| {
            let d = co.shape().distance_to_point(co.position(), c, true) as f64;
            nearest = nearest.min(d);
        });
        nearest
    }
}
