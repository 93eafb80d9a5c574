//! The layout a recording opens with: the 3D view of the flow beside the energy curves and,
//! for a flume run, the force on the dam and the front and trapping efficiency.

use super::Family;
use crate::scenario::Scenario;
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, TextDocumentView, TimePanel,
    TimeSeriesView, Vertical,
};

/// The blueprint of a run of `family`, on the timeline the run's time is read in: `t_star`
/// for a flume or a column, `sim_time` otherwise.
pub fn blueprint(family: Family, scenario: &Scenario) -> Blueprint {
    let flume = family == Family::Flume;
    let mut plots: Vec<ContainerLike> = vec![
        TextDocumentView::new("legend").with_origin("legend").into(),
        TimeSeriesView::new("energy / E_0")
            .with_origin("energy")
            .into(),
    ];
    if flume {
        let dam = scenario
            .flume
            .as_ref()
            .and_then(|f| f.dam.as_ref())
            .is_some_and(|d| d.built);
        if dam {
            plots.push(
                TimeSeriesView::new("force on each post (N)")
                    .with_origin("dam")
                    .into(),
            );
        }
        plots.push(
            TimeSeriesView::new("front (m along the bed from the top)")
                .with_contents(["/flume/front_m"])
                .into(),
        );
        plots.push(
            TimeSeriesView::new("trapping efficiency so far")
                .with_contents(["/flume/trapping_efficiency"])
                .into(),
        );
    }
    let shares: Vec<f32> = std::iter::once(1.0)
        .chain(std::iter::repeat_n(3.0, plots.len() - 1))
        .collect();
    let view = Spatial3DView::new("flow").with_origin("world");
    Blueprint::new(
        Horizontal::new([
            view.into(),
            Vertical::new(plots).with_row_shares(shares).into(),
        ])
        .with_column_shares([2.0, 1.0]),
    )
    .with_time_panel(TimePanel::new().with_timeline(if family == Family::Box {
        "sim_time"
    } else {
        "t_star"
    }))
}
