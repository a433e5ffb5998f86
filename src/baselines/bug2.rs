//! Bug2 (Lumelsky & Stepanov): along the M-line from the start to the target until an
//! obstacle is hit (the hit point H), then round the obstacle's boundary in a fixed direction
//! (here with the obstacle on the robot's right) until the M-line is met again nearer the target
//! than H with the way to the target free (leave, back to the M-line), or H comes back (the
//! target is unreachable: the robot stops and says so, and publishes it on [`MODE`]).
//!
//! Everything is by dead reckoning: the M-line runs from the start (the odometry origin) to
//! where the target sensor put the target in the first period. Boundary following is a
//! proportional controller on the right sonars' perpendicular distance to the wall, in the
//! right-hand rule's order: where the wall ends it arcs right round the corner (even with
//! something ahead on the left: that is the next obstacle, not this one's boundary), else it
//! turns left on the spot when something is ahead. The references leave the on-the-line
//! tolerance and the wall distance open; ours are in [`Bug2Config`].

use serde::{Deserialize, Serialize};

use super::MAX_TURN_RATE;
use crate::geometry::{Point, wrap_angle};
use crate::nav::dead_reckoning::Odometer;
use crate::robot::MAX_WHEEL_SPEED;
use crate::robot::sonar::{ANGLES_DEG, MAX_RANGE, RING_RADIUS, Readings};
use crate::robot::{Driver, RobotContext, WheelCommand};
use crate::telemetry::{self, Channel};

/// What Bug2 is doing each period, a mode ([`State`]).
pub const MODE: Channel = Channel { name: "bug2/mode", label: "Bug2", unit: "", color: [150, 60, 200] };

/// Settings of Bug2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Bug2Config {
    /// An obstacle this near ahead (front sonars) is a hit, m.
    pub hit_distance: f64,
    /// The wall is followed this far from the robot's centre, m.
    pub wall_distance: f64,
    /// Speed along the boundary, m/s.
    pub follow_speed: f64,
    /// Turn-rate gain on the wall-distance error, rad/s per m.
    pub wall_gain: f64,
    /// Radius of the arc round a corner where the wall ends, m.
    pub corner_radius: f64,
    /// The robot is on the M-line within this distance, m.
    pub line_tolerance: f64,
    /// Leaving needs the robot this much nearer the target than the hit point, m.
    pub leave_margin: f64,
    /// H has come back when the robot is this near it, after `loop_length` m round the boundary.
    pub return_tolerance: f64,
    /// Boundary travelled before H can count as come back, m.
    pub loop_length: f64,
    /// Turn-rate gain towards the target, 1/s.
    pub goal_gain: f64,
}

impl Default for Bug2Config {
    fn default() -> Self {
        Bug2Config {
            hit_distance: 0.35,
            wall_distance: 0.4,
            follow_speed: 0.1,
            wall_gain: 1.5,
            corner_radius: 0.4,
            line_tolerance: 0.1,
            leave_margin: 0.2,
            return_tolerance: 0.3,
            loop_length: 2.0,
            goal_gain: 1.5,
        }
    }
}

/// Where a boundary following started and how far it has gone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// Where the obstacle was hit.
    pub hit: Point,
    /// The hit point's distance to the target.
    pub hit_distance: f64,
    /// Path travelled since the hit, m.
    pub travelled: f64,
    /// A leave was tried and refused on this crossing of the M-line (one try per crossing: it
    /// is cleared when the robot is off the line again).
    pub tried_here: bool,
    /// The heading with which the robot first left the hit point's neighbourhood: H has come
    /// back only when it is reached again going the same way round, not when the boundary
    /// passes it the other way (down the other side of a corridor).
    pub departure: Option<f64>,
    /// A wall has been on the robot's right since the hit: where it ends, the corner is
    /// rounded even if something is ahead on the left.
    pub wall_seen: bool,
}

/// What Bug2 is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Heading along the M-line for the target.
    ToGoal,
    /// Round an obstacle from the hit point.
    Follow(Boundary),
    /// At an M-line point nearer than H with the target outside the sonars' view: turning on
    /// the spot to face it and see whether the way there is free.
    Facing {
        /// The boundary being followed.
        boundary: Boundary,
        /// The heading to turn back to if it is not.
        back_to: f64,
    },
    /// The way to the target was blocked: turning back to the boundary's heading.
    Resuming {
        /// The boundary being followed.
        boundary: Boundary,
        /// The heading the following was left at.
        heading: f64,
    },
    /// The hit point came back: the target cannot be reached.
    Unreachable,
}

impl Mode {
    /// The mode without its data, as published on [`MODE`].
    pub fn state(&self) -> State {
        match self {
            Mode::ToGoal => State::ToGoal,
            Mode::Follow(_) => State::Following,
            Mode::Facing { .. } => State::Facing,
            Mode::Resuming { .. } => State::Resuming,
            Mode::Unreachable => State::Unreachable,
        }
    }
}

/// What Bug2 is doing, without the boundary's data: the states of the [`MODE`] channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// Along the M-line.
    ToGoal,
    /// Round a boundary.
    Following,
    /// Turning to face the target at a leave point.
    Facing,
    /// Turning back to the boundary after a refused leave.
    Resuming,
    /// The hit point came back: the target is unreachable (the episode stops).
    Unreachable,
}

impl telemetry::Mode for State {
    const STATES: &'static [Self] =
        &[State::ToGoal, State::Following, State::Facing, State::Resuming, State::Unreachable];
    fn name(self) -> &'static str {
        match self {
            State::ToGoal => "to goal",
            State::Following => "following",
            State::Facing => "facing",
            State::Resuming => "resuming",
            State::Unreachable => "unreachable",
        }
    }
}

/// Within this of the target's bearing (or of the heading to resume) a turn on the spot is
/// done, rad.
const FACED: f64 = 0.15;
/// Headings within this of each other go the same way round a boundary, rad.
const SAME_WAY: f64 = std::f64::consts::FRAC_PI_2;
/// Targets within this bearing are in the front sonars' view (their cones reach about ±92°;
/// the reading towards a bearing is the nearest sonar's), rad.
const IN_VIEW: f64 = 1.05;

/// The Bug2 controller.
pub struct Bug2 {
    config: Bug2Config,
    odometer: Odometer,
    line: Option<(Point, Point)>,
    mode: Mode,
    last_position: Option<Point>,
    /// The control period, s (a turn on the spot stops at its angle).
    control_period: f64,
    /// Obstacles hit (boundaries followed).
    pub hits: u64,
}

impl Bug2 {
    /// A controller with these settings.
    pub fn new(config: Bug2Config) -> Self {
        Bug2 {
            config,
            odometer: Odometer::default(),
            line: None,
            mode: Mode::ToGoal,
            last_position: None,
            control_period: 0.1,
            hits: 0,
        }
    }

    /// What it is doing.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Whether it has found the target unreachable.
    pub fn unreachable(&self) -> bool {
        self.mode == Mode::Unreachable
    }

    /// The perpendicular distance to a wall on the right from the robot's centre (sonars at
    /// −80°, −60°, −40°), m; infinite when none is in range.
    fn right_wall(sonar: &Readings) -> f64 {
        (0..3)
            .filter(|&i| sonar[i] < MAX_RANGE)
            .map(|i| (RING_RADIUS + sonar[i]) * ANGLES_DEG[i].to_radians().sin().abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// The sonar reading nearest the direction `bearing` (robot frame, rad).
    fn reading_towards(sonar: &Readings, bearing: f64) -> f64 {
        let i = ANGLES_DEG
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1.to_radians() - bearing).abs().total_cmp(&(b.1.to_radians() - bearing).abs()))
            .map_or(4, |(i, _)| i);
        if bearing.abs() > 90f64.to_radians() { 0.0 } else { sonar[i] }
    }

    /// Whether the way towards the target (at `bearing`, `distance` away) is free of echoes.
    fn way_free(&self, sonar: &Readings, bearing: f64, distance: f64) -> bool {
        let reading = Self::reading_towards(sonar, bearing);
        reading > self.config.hit_distance * 1.5 || reading > distance
    }

    /// A turn on the spot towards `bearing` (robot frame), no further than it in one period.
    fn turn_towards(&self, bearing: f64) -> (f64, f64) {
        (0.0, (MAX_TURN_RATE * 0.5).min(bearing.abs() / self.control_period).copysign(bearing))
    }

    /// The period's `(v, ω)`.
    fn decide(&mut self, position: Point, heading: f64, target: Point, sonar: &Readings) -> (f64, f64) {
        let c = self.config;
        let (start, goal) = *self.line.get_or_insert((position, target));
        let step = self.last_position.replace(position).map_or(0.0, |p| p.distance(position));
        let bearing = wrap_angle((target - position).angle() - heading);
        let distance = position.distance(goal);
        let front = sonar[3].min(sonar[4]).min(sonar[5]);
        let to_goal = (c.goal_gain * bearing).clamp(-MAX_TURN_RATE, MAX_TURN_RATE);
        match self.mode {
            Mode::Unreachable => (0.0, 0.0),
            Mode::ToGoal => {
                if front < c.hit_distance {
                    self.hits += 1;
                    self.mode = Mode::Follow(Boundary {
                        hit: position,
                        hit_distance: distance,
                        travelled: 0.0,
                        tried_here: false,
                        departure: None,
                        wall_seen: false,
                    });
                    return (0.0, MAX_TURN_RATE * 0.5);
                }
                let v = MAX_WHEEL_SPEED * bearing.cos().max(0.0) * (front / (2.0 * c.hit_distance)).min(1.0);
                (v, to_goal)
            }
            Mode::Facing { mut boundary, back_to } => {
                if bearing.abs() > FACED {
                    return self.turn_towards(bearing);
                }
                if self.way_free(sonar, bearing, distance) {
                    self.mode = Mode::ToGoal;
                    return (0.0, to_goal);
                }
                // Blocked here: follow on, and try again at the next crossing.
                boundary.tried_here = true;
                self.mode = Mode::Resuming { boundary, heading: back_to };
                self.turn_towards(wrap_angle(back_to - heading))
            }
            Mode::Resuming { boundary, heading: resume } => {
                let left = wrap_angle(resume - heading);
                if left.abs() > FACED {
                    return self.turn_towards(left);
                }
                self.mode = Mode::Follow(boundary);
                (0.0, 0.0)
            }
            Mode::Follow(mut b) => {
                b.travelled += step;
                let on_line = position.distance_to_segment(start, goal) < c.line_tolerance;
                let nearer = distance < b.hit_distance - c.leave_margin;
                b.tried_here &= on_line;
                let near_hit = position.distance(b.hit) < c.return_tolerance;
                if !near_hit && b.departure.is_none() {
                    b.departure = Some(heading);
                }
                self.mode = Mode::Follow(b);
                if on_line && nearer && b.travelled > c.leave_margin && !b.tried_here {
                    if bearing.abs() > IN_VIEW {
                        // The sonars cannot tell whether the way is free: look.
                        self.mode = Mode::Facing { boundary: b, back_to: heading };
                        return self.turn_towards(bearing);
                    }
                    if self.way_free(sonar, bearing, distance) {
                        self.mode = Mode::ToGoal;
                        return (0.0, to_goal);
                    }
                    b.tried_here = true;
                    self.mode = Mode::Follow(b);
                }
                let same_way = b.departure.is_some_and(|d| wrap_angle(heading - d).abs() < SAME_WAY);
                if b.travelled > c.loop_length && near_hit && same_way {
                    self.mode = Mode::Unreachable;
                    return (0.0, 0.0);
                }
                let wall = Self::right_wall(sonar);
                let ends = wall.is_infinite() || wall > 2.0 * c.wall_distance;
                let ahead_right = sonar[3].min(sonar[4]);
                if !ends && !b.wall_seen {
                    b.wall_seen = true;
                    self.mode = Mode::Follow(b);
                }
                if ends && b.wall_seen && ahead_right >= c.hit_distance {
                    // The wall ends: round the corner to the right, whatever is ahead on the
                    // left (the right-hand rule: right before straight before left).
                    return (c.follow_speed, -c.follow_speed / c.corner_radius);
                }
                if front < c.hit_distance {
                    // Something ahead: turn left on the spot, keeping it on the right.
                    return (0.0, MAX_TURN_RATE * 0.5);
                }
                if ends {
                    // The wall ends: round the corner to the right.
                    return (c.follow_speed, -c.follow_speed / c.corner_radius);
                }
                let omega = (-c.wall_gain * (wall - c.wall_distance))
                    .clamp(-MAX_TURN_RATE * 0.5, MAX_TURN_RATE * 0.5);
                (c.follow_speed * (1.0 - omega.abs() / MAX_TURN_RATE), omega)
            }
        }
    }
}

impl Driver for Bug2 {
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let s = *ctx.sensors;
        self.control_period = ctx.control_period;
        let (pose, target) = self.odometer.update(&s, ctx.control_period);
        let (v, w) = self.decide(pose.position, pose.heading, target, &s.sonar);
        *ctx.command = WheelCommand::from_motion(v, w);
        ctx.telemetry.set_mode(&MODE, self.mode.state());
        if self.unreachable() {
            // It has given up: the episode ends here.
            *ctx.stop = true;
        }
    }

    fn report(&self) -> Vec<(&'static str, String)> {
        let mut out = vec![("obstacles hit", self.hits.to_string())];
        if self.unreachable() {
            out.push(("verdict", "the target is unreachable (the hit point came back)".into()));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hit_follow_leave_and_give_up() {
        let mut bug = Bug2::new(Bug2Config::default());
        let goal = Point::new(5.0, 0.0);
        let clear = [MAX_RANGE; 9];
        // The open way: along the M-line.
        let (v, w) = bug.decide(Point::new(0.0, 0.0), 0.0, goal, &clear);
        assert!(v > 0.1 && w.abs() < 1e-9);
        // A wall ahead: a hit, turning left.
        let mut wall = clear;
        wall[4] = 0.3;
        bug.decide(Point::new(1.0, 0.0), 0.0, goal, &wall);
        assert!(matches!(bug.mode(), Mode::Follow(b) if (b.hit_distance - 4.0).abs() < 1e-9));
        // Round the boundary and back on the M-line 1 m nearer than H, the way free: leave.
        let mut side = clear;
        side[0] = 0.3;
        bug.decide(Point::new(1.0, 0.5), 1.0, goal, &side);
        bug.decide(Point::new(2.0, 0.5), 0.0, goal, &side);
        bug.decide(Point::new(2.0, 0.02), -1.0, goal, &clear);
        assert_eq!(bug.mode(), Mode::ToGoal);
        // Round an obstacle and back at the hit point: unreachable.
        let mut bug = Bug2::new(Bug2Config::default());
        bug.decide(Point::new(0.0, 0.0), 0.0, goal, &clear);
        bug.decide(Point::new(1.0, 0.0), 0.0, goal, &wall);
        for p in [(1.0, 1.0), (2.5, 1.0), (2.5, -1.0), (1.0, -1.0), (1.0, -0.1)] {
            bug.decide(Point::new(p.0, p.1), 0.0, goal, &side);
        }
        assert!(bug.unreachable());
    }

    /// Where the wall on the right ends, the corner is rounded even with something ahead on
    /// the left (right before straight before left); before any wall has been on the right
    /// (just after the hit), something ahead is turned away from.
    #[test]
    fn the_corner_comes_before_an_obstacle_ahead_on_the_left() {
        let goal = Point::new(5.0, 0.0);
        let clear = [MAX_RANGE; 9];
        let mut ahead_left = clear;
        ahead_left[5] = 0.3;
        let mut side = clear;
        side[0] = 0.3;
        // A hit on something ahead on the left, no wall on the right yet: turn left.
        let mut bug = Bug2::new(Bug2Config::default());
        bug.decide(Point::new(0.0, 0.0), 0.0, goal, &clear);
        let (v, w) = bug.decide(Point::new(1.0, 0.0), 0.0, goal, &ahead_left);
        assert!(v == 0.0 && w > 0.0, "{v} {w}");
        let (v, w) = bug.decide(Point::new(1.0, 0.0), 0.2, goal, &ahead_left);
        assert!(v == 0.0 && w > 0.0, "{v} {w}");
        // A wall on the right, then it ends with something ahead on the left: round the corner.
        bug.decide(Point::new(1.0, 0.3), 1.0, goal, &side);
        let (v, w) = bug.decide(Point::new(1.0, 0.4), 1.0, goal, &ahead_left);
        assert!(v > 0.0 && w < 0.0, "rounds the corner to the right: {v} {w}");
        // Something straight ahead still turns it left.
        let mut ahead = clear;
        ahead[4] = 0.3;
        let (v, w) = bug.decide(Point::new(1.0, 0.5), 1.0, goal, &ahead);
        assert!(v == 0.0 && w > 0.0, "{v} {w}");
    }

    /// The hit point passed the other way round (down the other side of a dead end) is not
    /// the boundary coming back; reached again the same way round, it is.
    #[test]
    fn the_hit_point_comes_back_only_the_same_way_round() {
        let goal = Point::new(0.0, 5.0);
        let clear = [MAX_RANGE; 9];
        let mut wall = clear;
        wall[4] = 0.3;
        let mut side = clear;
        side[0] = 0.3;
        let up = std::f64::consts::FRAC_PI_2;
        let mut bug = Bug2::new(Bug2Config::default());
        bug.decide(Point::new(0.0, 0.0), up, goal, &clear);
        bug.decide(Point::new(0.0, 1.0), up, goal, &wall);
        // Away west along a wall, heading west, then back east past H on the other side.
        for x in [-0.5, -1.0, -1.5, -2.0] {
            bug.decide(Point::new(x, 1.0), std::f64::consts::PI, goal, &side);
        }
        for x in [-1.5, -1.0, -0.5, -0.1, 0.1] {
            bug.decide(Point::new(x, 0.85), 0.0, goal, &side);
        }
        assert!(matches!(bug.mode(), Mode::Follow(_)), "passed the other way: {:?}", bug.mode());
        // Round and back west through H: it has come back.
        for p in [(0.5, 0.85), (0.5, 1.2), (0.1, 1.0)] {
            bug.decide(Point::new(p.0, p.1), std::f64::consts::PI, goal, &side);
        }
        assert!(bug.unreachable(), "{:?}", bug.mode());
    }

    /// Back on the M-line with the target beside the robot (out of the sonars' view), Bug2
    /// turns to face it; a free way is taken, a blocked one followed on, and not tried again
    /// at the same crossing.
    #[test]
    fn a_target_out_of_view_is_looked_at_before_leaving() {
        let goal = Point::new(5.0, 0.0);
        let clear = [MAX_RANGE; 9];
        let mut wall = clear;
        wall[4] = 0.3;
        let mut side = clear;
        side[0] = 0.3;
        let to_line = |blocked: bool| {
            let mut bug = Bug2::new(Bug2Config::default());
            bug.decide(Point::new(0.0, 0.0), 0.0, goal, &clear);
            bug.decide(Point::new(1.0, 0.0), 0.0, goal, &wall);
            bug.decide(Point::new(1.0, 1.0), 0.0, goal, &side);
            bug.decide(Point::new(2.0, 1.0), 0.0, goal, &side);
            // Heading south on the far side of the obstacle: the target is 90° to the left.
            let heading = -std::f64::consts::FRAC_PI_2;
            let (v, w) = bug.decide(Point::new(2.0, 0.02), heading, goal, &side);
            assert!(matches!(bug.mode(), Mode::Facing { back_to, .. } if back_to == heading));
            assert!(v == 0.0 && w > 0.0, "turns left on the spot: {v} {w}");
            // Still turning until it faces the target.
            bug.decide(Point::new(2.0, 0.02), -0.5, goal, &side);
            assert!(matches!(bug.mode(), Mode::Facing { .. }));
            let ahead = if blocked { wall } else { clear };
            bug.decide(Point::new(2.0, 0.02), 0.0, goal, &ahead);
            bug
        };
        assert_eq!(to_line(false).mode(), Mode::ToGoal, "a free way is taken");
        let mut bug = to_line(true);
        assert!(matches!(bug.mode(), Mode::Resuming { .. }), "{:?}", bug.mode());
        let (v, w) = bug.decide(Point::new(2.0, 0.02), -0.5, goal, &clear);
        assert!(v == 0.0 && w < 0.0, "turns back right: {v} {w}");
        bug.decide(Point::new(2.0, 0.02), -1.5, goal, &clear);
        assert!(matches!(bug.mode(), Mode::Follow(_)), "{:?}", bug.mode());
        // On along the line, still within the crossing: no second look.
        bug.decide(Point::new(2.0, 0.0), -1.5, goal, &side);
        assert!(matches!(bug.mode(), Mode::Follow(_)), "{:?}", bug.mode());
    }
}
