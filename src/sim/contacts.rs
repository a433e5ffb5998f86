//! Contacts between the robot and the world, from Rapier's collision events.

use std::sync::Mutex;

use rapier2d::prelude::*;

use super::metrics::{Contact, ContactWith};
use super::{Simulation, TAG_MOVER};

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

impl Simulation {
    pub(super) fn record_contacts(&mut self) {
        let events = match self.events.0.lock() {
            Ok(mut v) => std::mem::take(&mut *v),
            Err(_) => return,
        };
        for e in events {
            if let CollisionEvent::Started(a, b, _) = e {
                let other = if a == self.robot_collider {
                    b
                } else if b == self.robot_collider {
                    a
                } else {
                    continue;
                };
                let Some(co) = self.physics.colliders.get(other) else { continue };
                let tag = co.user_data;
                let index = (tag & u64::MAX as u128) as usize;
                let with = if tag & TAG_MOVER != 0 {
                    ContactWith::Mover(index)
                } else {
                    ContactWith::Obstacle(index)
                };
                let p = self.robot().position;
                self.metrics.contacts.push(Contact { time_s: self.time, with, robot_position: (p.x, p.y) });
            }
        }
    }
}
