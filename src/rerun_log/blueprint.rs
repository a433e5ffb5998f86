//! The layouts recordings open with (Rerun blueprints): views of the world beside plots, written
//! as blueprint data so that every view can carry the settings the SDK's builder has no method
//! for. Time-series views show the episode from its start to the time cursor (without this the
//! viewer centres a window on the cursor, so a finished run's plots end half empty), and the time
//! panel follows the recording to its end.
//!
//! Ids are numbered, not random, so the same layout writes the same blueprint.

use rerun::RecordingStream;
use rerun::blueprint::components::{
    ColumnShare, ContainerKind, IncludedContent, LinkAxis, PlayState, QueryExpression, RootContainer,
    RowShare, TimeRange, ViewClass,
};
use rerun::external::re_log_types::{BlueprintActivationCommand, LogMsg, RecordingId};
use rerun::external::re_sdk_types::blueprint::archetypes::{
    ContainerBlueprint, TimeAxis, TimePanelBlueprint, ViewBlueprint, ViewContents, ViewportBlueprint,
};
use rerun::external::re_sdk_types::datatypes::{self, TimeRangeBoundary};
use uuid::Uuid;

use super::RerunError;

/// A layout: rows or columns of parts, each a view or another layout.
#[derive(Clone, Debug, PartialEq)]
pub enum Layout {
    /// Parts side by side, with their shares of the width.
    Horizontal(Vec<Layout>, Vec<f32>),
    /// Parts one above the other, with their shares of the height.
    Vertical(Vec<Layout>, Vec<f32>),
    /// Parts as tabs, one shown at a time.
    Tabs(Vec<Layout>),
    /// A single view.
    View(View),
}

/// One view: what it shows (everything under `origin`) and how.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// What kind of view.
    pub kind: ViewKind,
    /// Its title.
    pub name: String,
    /// The entity path it shows (everything under it).
    pub origin: String,
}

/// The kinds of views the recordings use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewKind {
    /// A 2D map.
    Map,
    /// Time series, from the start of the episode to the time cursor.
    Plot,
    /// A bar chart.
    Bars,
}

impl ViewKind {
    fn class(self) -> &'static str {
        match self {
            ViewKind::Map => "2D",
            ViewKind::Plot => "TimeSeries",
            ViewKind::Bars => "BarChart",
        }
    }
}

impl Layout {
    fn view(kind: ViewKind, name: impl Into<String>, origin: impl Into<String>) -> Layout {
        Layout::View(View { kind, name: name.into(), origin: origin.into() })
    }
    /// A 2D map of everything under `origin`.
    pub fn map(name: impl Into<String>, origin: impl Into<String>) -> Layout {
        Self::view(ViewKind::Map, name, origin)
    }
    /// Time series of everything under `origin`.
    pub fn plot(name: impl Into<String>, origin: impl Into<String>) -> Layout {
        Self::view(ViewKind::Plot, name, origin)
    }
    /// A bar chart of `origin`.
    pub fn bars(name: impl Into<String>, origin: impl Into<String>) -> Layout {
        Self::view(ViewKind::Bars, name, origin)
    }
    /// Parts side by side, equal widths.
    pub fn horizontal(parts: impl IntoIterator<Item = Layout>) -> Layout {
        Layout::Horizontal(parts.into_iter().collect(), Vec::new())
    }
    /// Parts one above the other, equal heights.
    pub fn vertical(parts: impl IntoIterator<Item = Layout>) -> Layout {
        Layout::Vertical(parts.into_iter().collect(), Vec::new())
    }
    /// The parts' shares of the width (horizontal) or height (vertical).
    pub fn shares(self, shares: impl IntoIterator<Item = f32>) -> Layout {
        match self {
            Layout::Horizontal(p, _) => Layout::Horizontal(p, shares.into_iter().collect()),
            Layout::Vertical(p, _) => Layout::Vertical(p, shares.into_iter().collect()),
            view => view,
        }
    }

    /// Every view of the layout, in order.
    pub fn views(&self) -> Vec<&View> {
        match self {
            Layout::View(v) => vec![v],
            Layout::Horizontal(parts, _) | Layout::Vertical(parts, _) | Layout::Tabs(parts) => {
                parts.iter().flat_map(Layout::views).collect()
            }
        }
    }

    /// Writes the layout as the active blueprint of `rec`, with the time panel on `timeline`,
    /// following the recording to its latest time.
    pub fn send(&self, rec: &RecordingStream, timeline: &str) -> Result<(), RerunError> {
        let app = rec.store_info().map(|i| i.application_id().clone()).unwrap_or_else(|| "nfnav".into());
        let (bp, storage) = rerun::RecordingStreamBuilder::new(app)
            .recording_id(RecordingId::random())
            .blueprint()
            .memory()?;
        // The viewer recognises blueprint data by this timeline.
        bp.set_time_sequence("blueprint", 0);
        let mut ids = 0u128;
        let root = self.log(&bp, &mut ids)?;
        let root = match self {
            // The root must be a container.
            Layout::View(_) => {
                let id = next_id(&mut ids);
                let arch = ContainerBlueprint::new(ContainerKind::Tabs)
                    .with_contents([IncludedContent(root.into())]);
                bp.log(format!("container/{id}"), &arch)?;
                id
            }
            _ => Uuid::parse_str(root.rsplit('/').next().unwrap_or_default()).unwrap_or_default(),
        };
        bp.log(
            "viewport",
            &ViewportBlueprint::new().with_root_container(RootContainer(root.into())).with_auto_views(false),
        )?;
        bp.log(
            "time_panel",
            &TimePanelBlueprint::new()
                .with_timeline(timeline.to_string())
                .with_play_state(PlayState::Following),
        )?;
        let msgs = storage.take();
        let blueprint_id = msgs.iter().find_map(|m| match m {
            LogMsg::SetStoreInfo(info) => Some(info.info.store_id.clone()),
            _ => None,
        });
        if let Some(blueprint_id) = blueprint_id {
            rec.send_blueprint(
                msgs,
                BlueprintActivationCommand { blueprint_id, make_active: true, make_default: false },
            );
        }
        Ok(())
    }

    /// Logs this part (children first) and returns its blueprint path.
    fn log(&self, bp: &RecordingStream, ids: &mut u128) -> Result<String, RerunError> {
        match self {
            Layout::View(v) => {
                let path = format!("view/{}", next_id(ids));
                bp.log(
                    format!("{path}/ViewContents"),
                    &ViewContents::new([QueryExpression("$origin/**".into())]),
                )?;
                bp.log(
                    path.as_str(),
                    &ViewBlueprint::new(ViewClass(v.kind.class().into()))
                        .with_display_name(v.name.clone())
                        .with_space_origin(v.origin.clone()),
                )?;
                if v.kind == ViewKind::Plot {
                    let whole_episode = datatypes::TimeRange {
                        start: TimeRangeBoundary::Infinite,
                        end: TimeRangeBoundary::AT_CURSOR,
                    };
                    bp.log(
                        format!("{path}/TimeAxis"),
                        &TimeAxis::new()
                            .with_link(LinkAxis::Independent)
                            .with_view_range(TimeRange(whole_episode)),
                    )?;
                }
                Ok(path)
            }
            Layout::Tabs(parts) => {
                let children = parts.iter().map(|p| p.log(bp, ids)).collect::<Result<Vec<_>, _>>()?;
                let arch = ContainerBlueprint::new(ContainerKind::Tabs)
                    .with_contents(children.into_iter().map(|c| IncludedContent(c.into())));
                let path = format!("container/{}", next_id(ids));
                bp.log(path.as_str(), &arch)?;
                Ok(path)
            }
            Layout::Horizontal(parts, shares) | Layout::Vertical(parts, shares) => {
                let children = parts.iter().map(|p| p.log(bp, ids)).collect::<Result<Vec<_>, _>>()?;
                let (kind, horizontal) = match self {
                    Layout::Horizontal(..) => (ContainerKind::Horizontal, true),
                    _ => (ContainerKind::Vertical, false),
                };
                let mut arch = ContainerBlueprint::new(kind)
                    .with_contents(children.into_iter().map(|c| IncludedContent(c.into())));
                if !shares.is_empty() {
                    arch = if horizontal {
                        arch.with_col_shares(shares.iter().map(|&s| ColumnShare(s.into())))
                    } else {
                        arch.with_row_shares(shares.iter().map(|&s| RowShare(s.into())))
                    };
                }
                let path = format!("container/{}", next_id(ids));
                bp.log(path.as_str(), &arch)?;
                Ok(path)
            }
        }
    }
}

fn next_id(ids: &mut u128) -> Uuid {
    *ids += 1;
    // A fixed prefix ("nfnav" in ASCII) and a counter: unique within a blueprint, and the same for
    // the same layout.
    Uuid::from_u128(0x6e66_6e61_7600_0000_0000_0000_0000_0000 | *ids)
}

/// The dashboard of a navigation run: the world beside the wheel speeds (Figs 15, 17), the
/// controller's inputs and outputs, the state memory and the rules' firing strengths; every
/// entity path under `prefix` (e.g. `"without_memory/"`, or `""`).
pub fn dashboard(prefix: &str) -> Layout {
    Layout::horizontal([
        Layout::map("World", format!("{prefix}world")),
        Layout::vertical([
            Layout::plot("Wheel speeds (m/s)", format!("{prefix}plots/wheel_speed")),
            Layout::plot("Controller inputs (m, rad, m/s)", format!("{prefix}plots/inputs")),
            Layout::plot("Accelerations (m/s²)", format!("{prefix}plots/accel")),
            Layout::plot("State memory (state, D_m, D_c in m)", format!("{prefix}plots/memory")),
            Layout::bars("Rule firing strengths q_k", format!("{prefix}rules")),
        ])
        .shares([0.28, 0.2, 0.16, 0.16, 0.2]),
    ])
    .shares([0.55, 0.45])
}

/// The dashboard of a run with several robots: every robot in one World view, and beside it
/// each robot's wheel speeds and controller inputs as tabs (one robot's plots at a time, so the
/// layout reads the same for 2 robots as for 16).
pub fn fleet(names: &[String]) -> Layout {
    let tabs = |what: &str, sub: &str| {
        Layout::Tabs(
            names
                .iter()
                .map(|n| {
                    Layout::plot(format!("{n}: {what}"), format!("plots/{}/{sub}", super::entity_name(n)))
                })
                .collect(),
        )
    };
    Layout::horizontal([
        Layout::map("World", "world"),
        Layout::vertical([tabs("wheel speeds (m/s)", "wheel_speed"), tabs("inputs (m, rad, m/s)", "inputs")]),
    ])
    .shares([0.62, 0.38])
}

/// The dashboard of a training recording: the demonstration run beside the criterion's curve.
pub fn training() -> Layout {
    Layout::horizontal([
        Layout::map("Demonstration", "world"),
        Layout::vertical([
            Layout::bars(
                "Training: mean E per sample ((cm/s²)²), epoch 0 = before",
                "training/error_per_epoch",
            ),
            Layout::plot("Desired accelerations ŷ (m/s²)", "plots/accel"),
            Layout::plot("Wheel speeds (m/s)", "plots/wheel_speed"),
        ]),
    ])
    .shares([0.55, 0.45])
}
