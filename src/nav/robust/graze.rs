//! Graze: backing away on an arc from a mover that closes in on a still robot from the side.
//!
//! Why: most of the crossing suite's remaining contacts came while the robot stood still and a
//! mover passed alongside, 4–10 cm off and closing slowly (under [`super::approach`]'s
//! `min_closing`, or beyond its horizon), while the mover's own echo kept the guard's strip
//! closed. Backing straight up (what [`super::retreat`] does) does not widen a gap at the side.
//!
//! Trigger: the robot has stood still for `window` s (over every period of it, within
//! `still_distance` m of where it stands and `still_turn` rad of its heading) and a reading under
//! `near` m at both ends of that time fell by more than `drop` m, three standard errors of the
//! difference of two readings at that range (the sonar's stated noise; none for exact sensors)
//! and the robot's own displacement, and the echo does not lie on an obstacle the echo map has
//! held since `heard_before` s before the window ([`EchoMap::heard_before`]). "Still" is
//! loose: the controller keeps turning while the guard holds the robot, and movers hit it so
//! (0.005 rad and 2 mm gained nothing on the crossing suite, 0.05 rad 4 worlds, 0.3 rad 7
//! more). A cone turning over a still obstacle fires it in
//! static worlds too, mostly at walls the sonars had heard there long before: `heard_before`
//! leaves those out (a mover's echo lies where nothing echoed seconds ago). The way check kept
//! every arc off every obstacle, but false arcs lengthened paths (docs/robust.md, "Walls heard
//! long ago"). Readings whose noise allowance exceeds `max_noise` m
//! are not looked at: the typical profile's is at least 8.5 cm, more than any graze falls in
//! 0.5 s, so with it the strategy is inert (it fired on noise, and an arc on a noisy map touched
//! a maze wall).
//!
//! Motion: back at `speed` m/s on an arc that swings the rear away from the echo's side
//! (`turn_rate` rad/s) for `hold` s. No sonar looks behind, so every period the disc at the pose
//! `look` s ahead on the arc must be known free: each of [`RIM_POINTS`] points on its rim that the
//! disc does not cover now lies within `tolerance` m of where the disc has been (the trail the
//! robot has driven: its body swept that free of static obstacles) or in a cell of the echo map
//! the sonars have seen free. And the disc must come no nearer to any obstacle of the map within
//! `margin` m of it on the side away from the echo (the echo's side holds the mover's own earlier
//! echoes). Otherwise the arc ends (or does not begin). Holding only the pose ahead to the trail
//! (within 8 cm) was no check: 4 cm ahead of a robot whose trail ends where it stands, it always
//! held, and an arc so vouched backed into a cylinder (`clutter_2_026`).

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::GivingWay;
use super::pipeline::{Period, Strategy};
use crate::geometry::{Point, wrap_angle};
use crate::nav::dead_reckoning::OdomPose;
use crate::nav::echo_map::EchoMap;
use crate::robot::ROBOT_RADIUS;
use crate::robot::WheelCommand;
use crate::robot::noise::check_non_negative;
use crate::robot::sonar::{ANGLES_DEG, COUNT};

/// Points on the rim of the disc ahead that must be known free (22.5° apart: 5 cm on the rim,
/// the echo map's cell).
pub const RIM_POINTS: usize = 16;

/// Settings of the graze strategy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GrazeConfig {
    /// Only readings nearer than this count, m.
    pub near: f64,
    /// How long the robot must have stood still, and the reading fallen, s.
    pub window: f64,
    /// Still: moved less than this over the window, m.
    pub still_distance: f64,
    /// Still: turned less than this over the window, rad.
    pub still_turn: f64,
    /// Fall of the reading beyond noise and own motion that counts as closing in, m.
    pub drop: f64,
    /// Readings noisier than this (three standard errors of a difference) cannot show a graze's
    /// fall, and are not looked at, m.
    pub max_noise: f64,
    /// Backing speed, m/s.
    pub speed: f64,
    /// Turn rate of the arc, rad/s.
    pub turn_rate: f64,
    /// How long one arc lasts, s.
    pub hold: f64,
    /// How far ahead on the arc the way is checked, s.
    pub look: f64,
    /// A point of the rim ahead this far beyond the disc's swept trail still counts as swept, m.
    pub tolerance: f64,
    /// Obstacles of the echo map this near the disc ahead must not come nearer, m.
    pub margin: f64,
    /// An echo that lies on an obstacle the echo map had heard this many seconds before the
    /// window began is a still obstacle, not a graze ([`EchoMap::heard_before`]): a cone turning
    /// on the spot over a wall heard long ago starts no arc (5 s, the default; shorter windows
    /// lost crossing worlds, docs/robust.md). `None`: every echo counts
    /// (`worlds/controllers/robust-graze-every-echo.ron`). A finite number of seconds, at least 0.
    #[serde(deserialize_with = "seconds_ago")]
    pub heard_before: Option<f64>,
}

/// A time back from now, rejected where the file gives it unless finite and at least 0 (the
/// noise model's check).
fn seconds_ago<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<f64>::deserialize(d)?.map(check_non_negative).transpose().map_err(serde::de::Error::custom)
}

impl Default for GrazeConfig {
    fn default() -> Self {
        GrazeConfig {
            near: 0.12,
            window: 0.5,
            still_distance: 0.01,
            still_turn: 0.3,
            drop: 0.003,
            max_noise: 0.05,
            speed: 0.08,
            turn_rate: 0.4,
            hold: 2.0,
            look: 0.5,
            tolerance: 0.01,
            margin: 0.05,
            heard_before: Some(5.0),
        }
    }
}

/// The graze strategy's state.
#[derive(Clone, Debug)]
pub struct Graze {
    config: GrazeConfig,
    /// Range noise stated by the sonar's datasheet: σ = `sigma` + `fraction` × range.
    sigma: f64,
    fraction: f64,
    /// The last readings and poses, newest last, one per period over the window.
    history: VecDeque<([f64; COUNT], OdomPose)>,
    /// Backing on the arc until this time, s, turning at this rate (sign: the side).
    until: f64,
    turn: f64,
    /// Arcs begun so far.
    pub arcs: u64,
}

impl Graze {
    /// A graze detector for sonars of the stated range noise (0 and 0 for exact sensors).
    pub fn new(config: GrazeConfig, sigma: f64, fraction: f64) -> Self {
        Graze {
            config,
            sigma,
            fraction,
            history: VecDeque::new(),
            until: f64::NEG_INFINITY,
            turn: 0.0,
            arcs: 0,
        }
    }

    /// The side (+1 left, −1 right) of the reading that closed in on the still robot, if one did.
    fn closing_side(
        &self,
        sonar: &[f64; COUNT],
        pose: OdomPose,
        periods: usize,
        still_obstacle: impl Fn(usize, f64) -> bool,
    ) -> Option<f64> {
        let c = &self.config;
        if self.history.len() < periods {
            return None;
        }
        let (then, from) = self.history[self.history.len() - periods];
        let moved = from.position.distance(pose.position);
        // Still over every period of the window, not only at its ends (a robot turning to and
        // fro comes back to the same heading with every cone swept meanwhile).
        let still = self.history.iter().all(|(_, p)| {
            p.position.distance(pose.position) < c.still_distance
                && wrap_angle(pose.heading - p.heading).abs() < c.still_turn
        });
        if !still {
            return None;
        }
        let mut nearest: Option<(f64, usize)> = None;
        for i in 0..COUNT {
            let (d, before) = (sonar[i], then[i]);
            let noise = 3.0 * (self.sigma + self.fraction * d) * std::f64::consts::SQRT_2;
            // Near at both ends of the window: a reading that comes into `near` from beyond it
            // is a cone turning onto an obstacle (or leaving a far one), not a graze.
            if d < c.near
                && before < c.near
                && noise <= c.max_noise
                && before - d > c.drop + noise + moved
                && nearest.is_none_or(|(n, _)| d < n)
                && !still_obstacle(i, d)
            {
                nearest = Some((d, i));
            }
        }
        let (_, i) = nearest?;
        // Straight ahead: the side whose nearest reading is nearer.
        let side = if ANGLES_DEG[i] != 0.0 {
            ANGLES_DEG[i].signum()
        } else {
            let left = sonar[COUNT / 2 + 1..].iter().cloned().fold(f64::INFINITY, f64::min);
            let right = sonar[..COUNT / 2].iter().cloned().fold(f64::INFINITY, f64::min);
            if left <= right { 1.0 } else { -1.0 }
        };
        Some(side)
    }

    /// The pose `t` s along the arc from `pose` (backing at `speed`, turning at `turn`).
    fn along_arc(&self, pose: OdomPose, t: f64) -> OdomPose {
        pose.along_arc(-self.config.speed, self.turn, t)
    }

    /// Whether the way `look` s ahead on the arc is vouched for: the rim of the disc there known
    /// free where the disc does not stand now (swept by the trail, `on_trail` within the disc's
    /// radius and the tolerance, or seen free by the sonars), and no nearer to any obstacle of
    /// the map on the side away from the echo. Cells on the echo's side are left out of that
    /// second test: a mover passing from behind leaves its echoes there (the map keeps them until
    /// a cone sees the cells free), and they refused most arcs it needed.
    fn way_clear(&self, pose: OdomPose, map: &EchoMap, on_trail: impl Fn(Point, f64) -> bool) -> bool {
        let c = &self.config;
        let ahead = self.along_arc(pose, c.look).position;
        let rim_known_free = (0..RIM_POINTS).all(|k| {
            let q = ahead
                + Point::from_angle(std::f64::consts::TAU * k as f64 / RIM_POINTS as f64) * ROBOT_RADIUS;
            // The map's one cell before the trail's scan of up to 200 points.
            q.distance(pose.position) <= ROBOT_RADIUS
                || map.seen_free(q)
                || on_trail(q, ROBOT_RADIUS + c.tolerance)
        });
        rim_known_free
            && map
                .obstacles_near(ahead, ROBOT_RADIUS + c.margin)
                // Left of the robot is +y; the echo's side has the sign of the turn.
                .filter(|&q| pose.to_local(q).y * self.turn <= 0.0)
                .all(|q| q.distance(ahead) >= q.distance(pose.position))
    }

    /// Takes the period's readings and pose; returns the command to back on the arc with, if
    /// the robot should. `on_trail(p, tolerance)` tells whether the trail driven passes within
    /// `tolerance` m of `p`.
    pub fn update(
        &mut self,
        sonar: &[f64; COUNT],
        pose: OdomPose,
        dt: f64,
        now: f64,
        map: &EchoMap,
        on_trail: impl Fn(Point, f64) -> bool,
    ) -> Option<WheelCommand> {
        let c = self.config;
        let periods = ((c.window / dt).round() as usize).max(1);
        let arcing = now < self.until;
        let still_obstacle = |i: usize, d: f64| {
            c.heard_before.is_some_and(|t| map.heard_before(pose, i, d, now - c.window - t))
        };
        let side = if arcing { None } else { self.closing_side(sonar, pose, periods, still_obstacle) };
        self.history.push_back((*sonar, pose));
        while self.history.len() > periods {
            self.history.pop_front();
        }
        if let Some(side) = side {
            // Turning towards the echo's side swings the rear away from it.
            self.turn = side * c.turn_rate;
        } else if !arcing {
            return None;
        }
        // The same check begins an arc and keeps it going.
        if !self.way_clear(pose, map, &on_trail) {
            self.until = f64::NEG_INFINITY;
            return None;
        }
        if side.is_some() {
            self.until = now + c.hold;
            self.arcs += 1;
        }
        Some(WheelCommand::from_motion(-c.speed, self.turn))
    }
}

impl Strategy for Graze {
    fn name(&self) -> &'static str {
        "graze"
    }
    fn take_over(&mut self, p: &mut Period<'_>, _command: WheelCommand) -> Option<WheelCommand> {
        let trail = &*p.trail;
        let arc =
            self.update(&p.sensors.sonar, p.pose, p.dt, p.now, p.map(), |q, tol| trail.passes_near(q, tol))?;
        p.giving_way = GivingWay::Graze;
        Some(arc)
    }
    fn report(&self, out: &mut Vec<(&'static str, String)>) {
        out.push(("graze arcs", self.arcs.to_string()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::echo_map::EchoMapConfig;
    use crate::robot::WHEEL_BASE;

    const DT: f64 = 0.1;

    fn at(x: f64, heading: f64) -> OdomPose {
        OdomPose { position: Point::new(x, 0.0), heading }
    }

    /// Readings of a ring with nothing near but `d` on sonar `i`.
    fn ring(i: usize, d: f64) -> [f64; COUNT] {
        let mut s = [1.0; COUNT];
        s[i] = d;
        s
    }

    /// A trail along the x axis from −2 m to 0.
    fn trail(p: Point, tolerance: f64) -> bool {
        (-2.0..=0.0).contains(&p.x) && p.y.abs() <= tolerance || p.distance(Point::new(0.0, 0.0)) <= tolerance
    }

    /// A map whose sonars have seen the space around the origin free: one sweep of 1 m readings
    /// from 0.6 m behind it facing +x, one from 0.6 m ahead facing −x.
    fn seen_around() -> EchoMap {
        let mut map = EchoMap::new(EchoMapConfig::default());
        map.update(at(-0.6, 0.0), &[1.0; COUNT], 0.0);
        map.update(at(0.6, std::f64::consts::PI), &[1.0; COUNT], 0.0);
        map
    }

    /// Runs `periods` periods at `pose`, the reading on sonar `i` falling by `fall` m per period
    /// from 0.11 m; returns the last command.
    fn stand(
        g: &mut Graze,
        map: &EchoMap,
        i: usize,
        fall: f64,
        periods: usize,
        t0: f64,
    ) -> Option<WheelCommand> {
        let mut out = None;
        for k in 0..periods {
            out =
                g.update(&ring(i, 0.11 - fall * k as f64), at(0.0, 0.0), DT, t0 + DT * k as f64, map, trail);
        }
        out
    }

    #[test]
    fn a_reading_closing_on_the_still_robot_starts_an_arc_swinging_the_rear_away() {
        let map = seen_around();
        let c = GrazeConfig::default();
        // Sonar 7 (+60°, the left) falls 1 mm per period: 5 mm over the 0.5 s window.
        let mut g = Graze::new(c, 0.0, 0.0);
        let cmd = stand(&mut g, &map, 7, 0.001, 6, 0.0).expect("no arc");
        assert_eq!(g.arcs, 1);
        // Backing, turning counter-clockwise: the rear (and the centre) go right, away from the echo.
        assert!(cmd.left < 0.0 && cmd.right < 0.0 && cmd.right > cmd.left, "{cmd:?}");
        let v = 0.5 * (cmd.left + cmd.right);
        let w = (cmd.right - cmd.left) / WHEEL_BASE;
        assert!((v + c.speed).abs() < 1e-12 && (w - c.turn_rate).abs() < 1e-12);
        let later = g.along_arc(at(0.0, 0.0), 1.0);
        assert!(later.position.x < 0.0 && later.position.y < 0.0, "{later:?}");
        // An echo on the right (sonar 1, −60°) turns the other way.
        let mut g = Graze::new(c, 0.0, 0.0);
        let cmd = stand(&mut g, &map, 1, 0.001, 6, 0.0).expect("no arc");
        assert!(cmd.left > cmd.right, "{cmd:?}");
    }

    #[test]
    fn no_arc_for_a_steady_reading_a_moving_robot_noise_or_far_echoes() {
        // The way is known free: only the trigger decides.
        let map = seen_around();
        let c = GrazeConfig::default();
        // Steady, or falling by the drop's 3 mm only over the window: nothing.
        let mut g = Graze::new(c, 0.0, 0.0);
        assert_eq!(stand(&mut g, &map, 7, 0.0, 20, 0.0), None);
        assert_eq!(stand(&mut g, &map, 7, 0.0005, 6, 5.0), None);
        // Beyond `near`: nothing.
        let mut g = Graze::new(GrazeConfig { near: 0.05, ..c }, 0.0, 0.0);
        assert_eq!(stand(&mut g, &map, 7, 0.001, 6, 0.0), None);
        // Within the stated noise (σ = 1 mm: 3σ√2 = 4.2 mm): 5 mm is not enough, 10 mm is.
        let mut g = Graze::new(c, 0.001, 0.0);
        assert_eq!(stand(&mut g, &map, 7, 0.001, 6, 0.0), None);
        let mut g = Graze::new(c, 0.001, 0.0);
        assert!(stand(&mut g, &map, 7, 0.002, 6, 0.0).is_some());
        // Noisier than `max_noise` (σ = 2 cm: 8.5 cm): not looked at, however far it falls.
        let mut g = Graze::new(c, 0.02, 0.0);
        assert_eq!(stand(&mut g, &map, 7, 0.02, 6, 0.0), None);
        // Turning on the spot at 0.4 rad/s (0.2 rad over the window) is still enough: the
        // guard holds the robot while the controller turns it, and movers hit it so.
        let mut g = Graze::new(c, 0.0, 0.0);
        let turning = (0..6).map(|k| {
            let s = ring(7, 0.11 - 0.001 * k as f64);
            g.update(&s, at(0.0, 0.04 * k as f64), DT, DT * k as f64, &map, trail)
        });
        assert_eq!(turning.filter(Option::is_some).count(), 1, "fires once the window is full");
        // Turning onto an obstacle: the cone's reading drops from 1 m to 8 cm within the window.
        let mut g = Graze::new(c, 0.0, 0.0);
        for k in 0..6 {
            let s = ring(7, if k < 3 { 1.0 } else { 0.08 });
            assert_eq!(g.update(&s, at(0.0, 0.04 * k as f64), DT, DT * k as f64, &map, trail), None);
        }
        // Turning to and fro: back at the same heading, but not still over the window.
        let mut g = Graze::new(c, 0.0, 0.0);
        for k in 0..6 {
            let heading = if k == 3 { c.still_turn + 0.05 } else { 0.0 };
            let s = ring(7, 0.11 - 0.001 * k as f64);
            assert_eq!(g.update(&s, at(0.0, heading), DT, DT * k as f64, &map, trail), None);
        }
        // Creeping forward 2 mm per period: the robot's own motion explains the fall.
        let mut g = Graze::new(c, 0.0, 0.0);
        for k in 0..6 {
            let s = ring(7, 0.11 - 0.0015 * k as f64);
            assert_eq!(g.update(&s, at(0.0015 * k as f64, 0.0), DT, DT * k as f64, &map, trail), None);
        }
    }

    #[test]
    fn no_arc_for_an_echo_on_an_obstacle_the_map_heard_long_before() {
        // The map heard an obstacle 11 cm off sonar 7 from 0 to 1 s; at 10 s its reading falls
        // as a graze's would (a cone turning over the obstacle's face reads so).
        let heard_from = |t0: f64| {
            let mut map = seen_around();
            for k in 0..10 {
                map.update(at(0.0, 0.0), &ring(7, 0.11), t0 + DT * k as f64);
            }
            map
        };
        let c = GrazeConfig { heard_before: Some(5.0), ..GrazeConfig::default() };
        let mut g = Graze::new(c, 0.0, 0.0);
        assert_eq!(stand(&mut g, &heard_from(0.0), 7, 0.001, 6, 10.0), None, "heard 9.5 s before");
        // Heard first 3 s before the window: it may be a mover's, and the arc begins.
        let mut g = Graze::new(c, 0.0, 0.0);
        assert!(stand(&mut g, &heard_from(6.5), 7, 0.001, 6, 10.0).is_some(), "heard 3 s before");
        // Without the test every such fall begins one.
        let mut g = Graze::new(GrazeConfig { heard_before: None, ..c }, 0.0, 0.0);
        assert!(stand(&mut g, &heard_from(0.0), 7, 0.001, 6, 10.0).is_some());
    }

    #[test]
    fn the_arc_ends_after_its_hold_or_where_the_way_is_not_vouched_for() {
        let c = GrazeConfig::default();
        let empty = EchoMap::new(EchoMapConfig::default());
        let seen = seen_around();
        let mut g = Graze::new(c, 0.0, 0.0);
        assert!(stand(&mut g, &seen, 7, 0.001, 6, 0.0).is_some());
        let start = 0.5;
        assert!(g.update(&ring(7, 0.2), at(-0.05, 0.2), DT, start + c.hold - 0.05, &seen, trail).is_some());
        assert_eq!(g.update(&ring(7, 0.2), at(-0.05, 0.2), DT, start + c.hold + 0.05, &seen, trail), None);
        // Turned 0.2 rad on the spot beside the straight trail, the arc leaves the strip the disc
        // swept by more than the tolerance: on a map that has not seen that space free, no arc.
        let mut g = Graze::new(c, 0.0, 0.0);
        for k in 0..6 {
            g.update(&ring(7, 0.11 - 0.001 * k as f64), at(0.0, 0.2), DT, DT * k as f64, &empty, trail);
        }
        assert_eq!(g.arcs, 0);
        // No trail behind (the robot has not been there): no arc at all.
        let mut g = Graze::new(c, 0.0, 0.0);
        let mut none = None;
        for k in 0..6 {
            none = none.or(g.update(
                &ring(7, 0.11 - 0.001 * k as f64),
                at(0.0, 0.0),
                DT,
                DT * k as f64,
                &empty,
                |_, _| false,
            ));
        }
        assert_eq!((none, g.arcs), (None, 0));
        // A trail that ends where the robot stands but came in from the side (along +y, then
        // a turn on the spot to face +x): the pose ahead is 4 cm from the trail's end, but the
        // rim behind it was never swept, and the map has not seen it: no arc. Once a sweep of
        // the sonars has seen it free: the arc.
        let from_the_side = |p: Point, tol: f64| {
            (-2.0..=0.0).contains(&p.y) && p.x.abs() <= tol || p.distance(Point::new(0.0, 0.0)) <= tol
        };
        for (map, expected) in [(&empty, 0), (&seen, 1)] {
            let mut g = Graze::new(c, 0.0, 0.0);
            for k in 0..6 {
                let s = ring(7, 0.11 - 0.001 * k as f64);
                g.update(&s, at(0.0, 0.0), DT, DT * k as f64, map, from_the_side);
            }
            assert_eq!(g.arcs, expected);
        }
        // An obstacle of the map behind on the arc's way, that the arc would come nearer to:
        // no arc; the same obstacle ahead of the robot, which the arc leaves behind: the arc.
        let mut behind = EchoMap::new(EchoMapConfig::default());
        let mut g = Graze { turn: c.turn_rate, ..Graze::new(c, 0.0, 0.0) };
        let ahead_of_arc = g.along_arc(at(0.0, 0.0), c.look).position;
        behind.mark_obstacle(ahead_of_arc + Point::new(-(ROBOT_RADIUS + 0.02), 0.0), 0.03);
        assert_eq!(stand(&mut g, &behind, 7, 0.001, 6, 0.0), None);
        assert_eq!(g.arcs, 0);
        // The same obstacle on the echo's side (the left, a mover's earlier echoes): not
        // looked at, the arc goes on the trail alone.
        let mut echo_side = EchoMap::new(EchoMapConfig::default());
        let mut g = Graze { turn: c.turn_rate, ..Graze::new(c, 0.0, 0.0) };
        let left_behind = Point::new(ahead_of_arc.x - (ROBOT_RADIUS + 0.02), 0.03);
        assert!(left_behind.distance(ahead_of_arc) < ROBOT_RADIUS + c.margin);
        echo_side.mark_obstacle(left_behind, 0.03);
        assert!(stand(&mut g, &echo_side, 7, 0.001, 6, 0.0).is_some());
        // An echo on the right turns the arc the other way: the left is then the side away from
        // it, and that obstacle refuses the arc.
        let mut g = Graze::new(c, 0.0, 0.0);
        assert_eq!(stand(&mut g, &echo_side, 1, 0.001, 6, 0.0), None);
        let mut front = EchoMap::new(EchoMapConfig::default());
        front.mark_obstacle(Point::new(0.1, 0.0), 0.03);
        let mut g = Graze::new(c, 0.0, 0.0);
        assert!(stand(&mut g, &front, 7, 0.001, 6, 0.0).is_some());
    }
}
