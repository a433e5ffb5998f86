//! What a controller publishes each control period for loggers and recorders: named values on
//! channels. A channel says once what it carries (its name, a label, a unit), and writers and
//! readers share that one definition; the simulator passes telemetry on without knowing any
//! channel. A navigator's [`Beliefs`] (its map, its route, what it takes for movers) go the same
//! way, but only when a plugin asks for them: drawing a map costs more than navigating by it.

use crate::geometry::Point;

/// A telemetry channel: where a value goes and what it means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Channel {
    /// A path, `group/name` (the logger plots `inputs/d_left` under `plots/inputs/d_left`).
    pub name: &'static str,
    /// A short label for legends, e.g. `d_l`.
    pub label: &'static str,
    /// The SI unit of the values ("" for none).
    pub unit: &'static str,
    /// A colour for plots (sRGB).
    pub color: [u8; 3],
}

impl Channel {
    /// The group of the channel (the part of its name before the first `/`).
    pub fn group(&self) -> &'static str {
        self.name.split_once('/').map_or(self.name, |(g, _)| g)
    }
}

/// A value that is one of a few named states (a navigator's mode), published on a channel as
/// its number: state `k` of [`Mode::STATES`] is `k`, so plots step between them and readers get
/// the state back with [`Telemetry::mode`].
pub trait Mode: Copy + PartialEq + 'static {
    /// Every state, in the order of their numbers.
    const STATES: &'static [Self];
    /// The state's name, for legends and traces.
    fn name(self) -> &'static str;
    /// The state's number on its channel.
    fn number(self) -> f64 {
        Self::STATES.iter().position(|s| *s == self).expect("every state is in STATES") as f64
    }
}

/// What a navigator believes about its surroundings this period, in its own odometry frame (the
/// start at the origin, facing +x; metres): where a viewer draws it beside the truth, a
/// failure can be seen rather than read from a trace.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Beliefs {
    /// Where it believes it is, and its heading (rad).
    pub pose: Option<(Point, f64)>,
    /// Where it believes the target is.
    pub target: Option<Point>,
    /// What drives the wheels this period: the strategy whose command they got ("" if unsaid).
    pub doing: &'static str,
    /// The centres of its map's obstacle cells and the cells' side (m), in the periods it
    /// publishes them (a map changes slowly and is large: not every period).
    pub map: Option<(f64, Vec<Point>)>,
    /// The way it means to go, from where it is.
    pub route: Vec<Point>,
    /// The point along the way it steers for.
    pub subgoal: Option<Point>,
    /// Echoes it takes for movers: where each is now and where it expects it at its horizon.
    pub movers: Vec<(Point, Point)>,
}

impl Beliefs {
    /// Whether nothing was published (a navigator that keeps no beliefs).
    pub fn is_empty(&self) -> bool {
        self.pose.is_none()
            && self.target.is_none()
            && self.map.is_none()
            && self.route.is_empty()
            && self.subgoal.is_none()
            && self.movers.is_empty()
    }

    fn clear(&mut self) {
        self.pose = None;
        self.target = None;
        self.doing = "";
        self.map = None;
        self.route.clear();
        self.subgoal = None;
        self.movers.clear();
    }
}

/// The values published in one control period: scalars and arrays, by channel, and the
/// navigator's beliefs when they are asked for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Telemetry {
    scalars: Vec<(&'static Channel, f64)>,
    arrays: Vec<(&'static Channel, Vec<f64>)>,
    /// `Some` while a plugin wants beliefs (kept over [`Telemetry::clear`]).
    beliefs: Option<Beliefs>,
}

impl Telemetry {
    /// Forgets the values (keeping the arrays' buffers, and whether beliefs are wanted).
    pub fn clear(&mut self) {
        self.scalars.clear();
        self.arrays.iter_mut().for_each(|(_, v)| v.clear());
        if let Some(b) = &mut self.beliefs {
            b.clear();
        }
    }
    /// Asks the controller for its beliefs from now on (`true`), or stops asking.
    pub fn want_beliefs(&mut self, wanted: bool) {
        if wanted != self.beliefs.is_some() {
            self.beliefs = wanted.then(Beliefs::default);
        }
    }
    /// Where a controller writes its beliefs, if they are wanted this period.
    pub fn beliefs_mut(&mut self) -> Option<&mut Beliefs> {
        self.beliefs.as_mut()
    }
    /// The beliefs published this period, if they were wanted.
    pub fn beliefs(&self) -> Option<&Beliefs> {
        self.beliefs.as_ref()
    }
    /// Publishes (or replaces) a scalar.
    pub fn set(&mut self, channel: &'static Channel, value: f64) {
        match self.scalars.iter_mut().find(|(c, _)| c.name == channel.name) {
            Some(slot) => slot.1 = value,
            None => self.scalars.push((channel, value)),
        }
    }
    /// The scalar published on `channel` this period.
    pub fn get(&self, channel: &Channel) -> Option<f64> {
        self.scalars.iter().find(|(c, _)| c.name == channel.name).map(|(_, v)| *v)
    }
    /// Publishes (or replaces) a mode, as its number.
    pub fn set_mode<M: Mode>(&mut self, channel: &'static Channel, mode: M) {
        self.set(channel, mode.number());
    }
    /// The mode published on `channel` this period.
    pub fn mode<M: Mode>(&self, channel: &Channel) -> Option<M> {
        let k = self.get(channel)?;
        M::STATES.iter().copied().find(|s| s.number() == k)
    }
    /// Publishes (or replaces) an array, reusing its buffer.
    pub fn set_array(&mut self, channel: &'static Channel, values: &[f64]) {
        match self.arrays.iter_mut().find(|(c, _)| c.name == channel.name) {
            Some(slot) => {
                slot.1.clear();
                slot.1.extend_from_slice(values);
            }
            None => self.arrays.push((channel, values.to_vec())),
        }
    }
    /// The array published on `channel` this period (none if empty).
    pub fn array(&self, channel: &Channel) -> Option<&[f64]> {
        self.arrays
            .iter()
            .find(|(c, _)| c.name == channel.name)
            .map(|(_, v)| v.as_slice())
            .filter(|v| !v.is_empty())
    }
    /// Every scalar of this period, in the order first published.
    pub fn scalars(&self) -> impl Iterator<Item = (&'static Channel, f64)> + '_ {
        self.scalars.iter().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Channel = Channel { name: "g/a", label: "a", unit: "m", color: [0, 0, 0] };
    const B: Channel = Channel { name: "g/b", label: "b", unit: "", color: [0, 0, 0] };

    #[test]
    fn values_are_kept_by_channel_and_cleared() {
        let mut t = Telemetry::default();
        t.set(&A, 1.0);
        t.set(&B, 2.0);
        t.set(&A, 3.0);
        assert_eq!(t.get(&A), Some(3.0));
        assert_eq!(t.scalars().map(|(c, v)| (c.name, v)).collect::<Vec<_>>(), [("g/a", 3.0), ("g/b", 2.0)]);
        t.set_array(&B, &[1.0, 2.0]);
        assert_eq!(t.array(&B), Some(&[1.0, 2.0][..]));
        t.clear();
        assert_eq!((t.get(&A), t.array(&B)), (None, None));
        assert_eq!(A.group(), "g");
    }

    #[test]
    fn beliefs_are_there_only_while_wanted_and_cleared_each_period() {
        let mut t = Telemetry::default();
        assert!(t.beliefs_mut().is_none(), "nobody asked");
        t.want_beliefs(true);
        let b = t.beliefs_mut().expect("asked for");
        b.doing = "pursuit";
        b.route.push(Point::new(1.0, 2.0));
        b.map = Some((0.05, vec![Point::new(0.5, 0.5)]));
        t.clear();
        assert_eq!(t.beliefs(), Some(&Beliefs::default()), "still wanted, emptied");
        t.want_beliefs(false);
        assert!(t.beliefs().is_none());
    }

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Light {
        Red,
        Green,
    }
    impl Mode for Light {
        const STATES: &'static [Self] = &[Light::Red, Light::Green];
        fn name(self) -> &'static str {
            match self {
                Light::Red => "red",
                Light::Green => "green",
            }
        }
    }

    #[test]
    fn a_mode_is_published_as_its_number_and_read_back() {
        let mut t = Telemetry::default();
        assert_eq!(t.mode::<Light>(&A), None);
        t.set_mode(&A, Light::Green);
        assert_eq!((t.get(&A), t.mode(&A)), (Some(1.0), Some(Light::Green)));
        t.set(&A, 7.0);
        assert_eq!(t.mode::<Light>(&A), None, "no state of that number");
    }
}
