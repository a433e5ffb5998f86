//! Contacts between the robot and the world. Rapier reports a pair once the shapes come within
//! its prediction distance (2 cm by default, so that its solver sees contacts coming); a contact
//! here is a touch: the pair is watched from that report until the shapes' distance is at most
//! [`TOUCH`], and counted then, once, until Rapier reports the pair apart again.

use std::sync::Mutex;

use rapier2d::prelude::*;

use super::metrics::{Contact, ContactWith, MoverHit, RobotMotion};
use super::{Simulation, TAG_MOVER};
use crate::geometry::Point;

/// The largest gap between the robot's disc and an obstacle that counts as touching, m.
pub const TOUCH: f64 = 1e-3;

/// Collects Rapier's collision events during a step.
#[derive(Default)]
pub(super) struct EventLog(Mutex<Vec<CollisionEvent>>);

impl EventHandler for EventLog {
    fn handle_collision_event(
        &self,
        _: &RigidBodySet,
        _: &ColliderSet,
        event: CollisionEvent,
        _: Option<&ContactPair>,
    ) {
        if let Ok(mut v) = self.0.lock() {
            v.push(event);
        }
    }
    fn handle_contact_force_event(
        &self,
        _: Real,
        _: &RigidBodySet,
        _: &ColliderSet,
        _: &ContactPair,
        _: Real,
    ) {
    }
    fn handle_soft_body_tear_event(&self, _: &SoftBodySet, _: &SoftBodyTearEvent) {}
}

/// The pairs Rapier reports near, and whether each has touched yet.
#[derive(Default)]
pub(super) struct NearPairs(Vec<(ColliderHandle, bool)>);

impl Simulation {
    pub(super) fn record_contacts(&mut self) {
        let events = match self.events.0.lock() {
            Ok(mut v) => std::mem::take(&mut *v),
            Err(_) => return,
        };
        for e in events {
            let (a, b) = (e.collider1(), e.collider2());
            let other = if a == self.robot_collider {
                b
            } else if b == self.robot_collider {
                a
            } else {
                continue;
            };
            if e.started() {
                if !self.near.0.iter().any(|(h, _)| *h == other) {
                    self.near.0.push((other, false));
                }
            } else {
                self.near.0.retain(|(h, _)| *h != other);
            }
        }
        if self.near.0.is_empty() {
            return;
        }
        let (Some(robot), time) = (self.physics.colliders.get(self.robot_collider), self.time) else {
            return;
        };
        let robot_now = self.robot();
        let p = robot_now.position;
        let mut hits = Vec::new();
        for (other, touched) in self.near.0.iter_mut().filter(|(_, t)| !*t) {
            let Some(co) = self.physics.colliders.get(*other) else { continue };
            let gap =
                rapier2d::parry::query::distance(robot.position(), robot.shape(), co.position(), co.shape());
            if gap.is_ok_and(|g| g.distance as f64 <= TOUCH) {
                *touched = true;
                let tag = co.user_data;
                let index = (tag & u64::MAX as u128) as usize;
                let with = if tag & TAG_MOVER != 0 {
                    ContactWith::Mover(index)
                } else {
                    ContactWith::Obstacle(index)
                };
                hits.push(Contact { time_s: time, with, robot_position: (p.x, p.y), mover: None });
            }
        }
        for mut c in hits {
            if let ContactWith::Mover(i) = c.with {
                c.mover = Some(self.mover_hit(i, &robot_now));
            }
            self.metrics.contacts.push(c);
        }
    }

    /// How mover `i`'s hit came about (see [`MoverHit`]).
    fn mover_hit(&self, i: usize, robot: &super::RobotState) -> MoverHit {
        let motion = &self.world.movers[i].motion;
        let bearing = |from: Point, heading: f64, at: Point| {
            crate::geometry::wrap_angle((at - from).angle() - heading).to_degrees()
        };
        let before = self.time - 2.0;
        let (p0, h0) = self.metrics.pose_at(before).unwrap_or((robot.position, robot.heading));
        let speed = robot.velocity.dot(Point::from_angle(robot.heading));
        MoverHit {
            bearing_deg: bearing(robot.position, robot.heading, motion.position(self.time)),
            bearing_before_deg: bearing(p0, h0, motion.position(before.max(0.0))),
            robot_motion: RobotMotion::of(speed, robot.yaw_rate),
            mover_speed: motion.velocity(self.time).norm(),
        }
    }
}
