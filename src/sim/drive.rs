//! The differential drive: two Rapier wheel joints between a fixed ground body and the chassis.
//!
//! In a top-down world there is no floor contact, so each wheel is a `GenericJoint` with no
//! locked axes and two force-limited velocity motors at the wheel's contact point: traction along
//! the rolling direction (force limit = wheel torque / wheel radius, target = the commanded wheel
//! speed clamped to ±0.15 m/s) and lateral grip (target 0, force limit = μ × wheel load), so
//! other bodies can still push the robot. Before each step the ground-side frame is re-anchored at
//! the wheel, oriented at the heading predicted for mid-step, so the axes turn with the robot.
//!
//! Touching a joint makes Rapier rebuild its joint layout for the step, most of what a step costs
//! beyond Rapier's own. With [`SimConfig::wheel_axes_tolerance`](super::SimConfig) the joints are
//! left alone while the wheel targets are unchanged and the mid-step heading lies within the
//! tolerance of the one they were anchored at: the axes then lag the chassis by at most that
//! angle. (Only the ground frame's orientation matters: Rapier applies a free axis's force at the
//! chassis-side anchor, and the ground body does not move, so a stale anchor point changes nothing.)

use rapier2d::prelude::*;

use crate::robot::WheelCommand;
use crate::robot::{MAX_WHEEL_SPEED, RobotSpec, WHEEL_BASE};

/// Velocity-motor factor: large makes a stiff servo whose acceleration only the force limit
/// bounds (in Rapier's default acceleration-based motor model).
const MOTOR_FACTOR: Real = 1.0e4;

/// Lateral offsets of the left and right wheels in the robot frame (y left), m.
const WHEEL_Y: [f64; 2] = [WHEEL_BASE / 2.0, -WHEEL_BASE / 2.0];

pub(crate) struct Drive {
    joints: [ImpulseJointHandle; 2],
    chassis: RigidBodyHandle,
    /// Largest lag of the axes behind the heading before they are re-anchored, rad; `None`:
    /// re-anchored every step.
    axes_tolerance: Option<Real>,
    /// The mid-step heading and the wheel targets the joints were last set to.
    anchored: Option<(Real, [Real; 2])>,
}

impl Drive {
    pub fn new(
        world: &mut PhysicsWorld,
        ground: RigidBodyHandle,
        chassis: RigidBodyHandle,
        spec: &RobotSpec,
        axes_tolerance: Option<f64>,
    ) -> Self {
        let joints = WHEEL_Y.map(|y| {
            let joint = GenericJointBuilder::new(JointAxesMask::empty())
                .local_frame2(Pose::translation(0.0, y as Real))
                .motor_velocity(JointAxis::LinX, 0.0, MOTOR_FACTOR)
                .motor_max_force(JointAxis::LinX, spec.traction_force() as Real)
                .motor_velocity(JointAxis::LinY, 0.0, MOTOR_FACTOR)
                .motor_max_force(JointAxis::LinY, spec.grip_force() as Real)
                .build();
            world.insert_impulse_joint(ground, chassis, joint)
        });
        Drive { joints, chassis, axes_tolerance: axes_tolerance.map(|t| t as Real), anchored: None }
    }

    /// Sets the wheel targets for the coming step and re-anchors the joints (unless, with an axes
    /// tolerance, neither has moved enough to matter).
    pub fn apply(&mut self, world: &mut PhysicsWorld, command: WheelCommand, dt: Real) {
        let body = &world.bodies[self.chassis];
        let (pos, heading, omega) = (*body.position(), body.rotation().angle(), body.angvel());
        let mid_heading = heading + omega * dt / 2.0;
        let targets = [command.left, command.right].map(|v| {
            let v = if v.is_finite() { v } else { 0.0 };
            v.clamp(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED) as Real
        });
        if self.anchoring_holds(mid_heading, targets) {
            return;
        }
        self.anchored = Some((mid_heading, targets));
        for ((handle, y), target) in self.joints.iter().zip(WHEEL_Y).zip(targets) {
            let anchor = pos.transform_point(Vector::new(0.0, y as Real));
            if let Some(joint) = world.impulse_joints.get_mut(*handle, true) {
                joint.data.set_local_frame1(Pose::new(anchor, mid_heading));
                joint.data.set_motor_velocity(JointAxis::LinX, target, MOTOR_FACTOR);
            }
        }
    }

    /// Whether the joints as last set still do, within the axes tolerance.
    fn anchoring_holds(&self, mid_heading: Real, targets: [Real; 2]) -> bool {
        match (self.axes_tolerance, self.anchored) {
            (Some(tolerance), Some((heading, anchored_targets))) => {
                anchored_targets == targets && (mid_heading - heading).abs() <= tolerance
            }
            _ => false,
        }
    }
}
