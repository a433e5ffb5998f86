//! Contacts between the robot and the world. Rapier reports a pair once the shapes come within
//! its prediction distance (2 cm by default, so that its solver sees contacts coming); a contact
//! here is a touch: the pair is watched from that report until the shapes' distance is at most
//! [`TOUCH`], and counted then, once, until Rapier reports the pair apart again.

use std::sync::Mutex;

use rapier2d::prelude::*;

use super::metrics::{Contact, ContactWith, MoverHit, RobotMotion};
use super::{Simulation, TAG_MOVER, TAG_ROBOT};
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
        for i in 0..self.robots.len() {
            self.record_contacts_of(i, &events);
        }
    }

    /// Robot `i`'s pairs reported near or apart in this step's events, and its new touches.
    fn record_contacts_of(&mut self, i: usize, events: &[CollisionEvent]) {
        let me = self.robots[i].collider;
        let near = &mut self.robots[i].near;
        for e in events {
            let (a, b) = (e.collider1(), e.collider2());
            let other = if a == me {
                b
            } else if b == me {
                a
            } else {
                continue;
            };
            if e.started() {
                if !near.0.iter().any(|(h, _)| *h == other) {
                    near.0.push((other, false));
                }
            } else {
                near.0.retain(|(h, _)| *h != other);
            }
        }
        if near.0.is_empty() {
            return;
        }
        let (Some(robot), time) = (self.physics.colliders.get(me), self.time) else {
            return;
        };
        let robot_now = self.robot_of(i);
        let p = robot_now.position;
        let mut hits = Vec::new();
        for (other, touched) in self.robots[i].near.0.iter_mut().filter(|(_, t)| !*t) {
            let Some(co) = self.physics.colliders.get(*other) else { continue };
            let gap =
                rapier2d::parry::query::distance(robot.position(), robot.shape(), co.position(), co.shape());
            if gap.is_ok_and(|g| g.distance as f64 <= TOUCH) {
                *touched = true;
                let tag = co.user_data;
                let index = (tag & u64::MAX as u128) as usize;
                let with = if tag & TAG_MOVER != 0 {
                    ContactWith::Mover(index)
                } else if tag & TAG_ROBOT != 0 {
                    ContactWith::Robot(index)
                } else {
                    ContactWith::Obstacle(index)
                };
                hits.push(Contact {
                    time_s: time,
                    with,
                    robot_position: (p.x, p.y),
                    mover: None,
                    robot: None,
                });
            }
        }
        for mut c in hits {
            match c.with {
                ContactWith::Mover(m) => c.mover = Some(self.mover_hit(i, m, &robot_now)),
                ContactWith::Robot(r) => c.robot = Some(self.robots[r].name.clone()),
                ContactWith::Obstacle(_) => {}
            }
            self.robots[i].metrics.contacts.push(c);
        }
    }

    /// How mover `i`'s hit came about (see [`MoverHit`]).
    fn mover_hit(&self, robot_index: usize, i: usize, robot: &super::RobotState) -> MoverHit {
        let motion = &self.world.movers[i].motion;
        let bearing = |from: Point, heading: f64, at: Point| {
            crate::geometry::wrap_angle((at - from).angle() - heading).to_degrees()
        };
        let before = self.time - 2.0;
        let (p0, h0) =
            self.robots[robot_index].metrics.pose_at(before).unwrap_or((robot.position, robot.heading));
        let speed = robot.velocity.dot(Point::from_angle(robot.heading));
        MoverHit {
            bearing_deg: bearing(robot.position, robot.heading, motion.position(self.time)),
            bearing_before_deg: bearing(p0, h0, motion.position(before.max(0.0))),
            robot_motion: RobotMotion::of(speed, robot.yaw_rate),
            mover_speed: motion.velocity(self.time).norm(),
        }
    }
}
