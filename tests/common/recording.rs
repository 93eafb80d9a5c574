//! A recording read back with rerun's own decoder.

use rerun::log::{Chunk, LogMsg};
use rerun::{Component, ComponentIdentifier};
use std::collections::BTreeMap;
use std::path::Path;

/// The chunks of a recording's data store, by entity path (with its leading `/`), and what
/// came with them.
pub struct Recording {
    /// Chunks of the recording store.
    pub chunks: BTreeMap<String, Vec<Chunk>>,
    /// Application id of the recording store.
    pub application_id: String,
    /// Recording id of the recording store.
    pub recording_id: String,
    /// Data messages of blueprint stores (the layout).
    pub blueprint_messages: usize,
}

/// Reads the recording at `path`.
pub fn read(path: &Path) -> Recording {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut rec = Recording {
        chunks: BTreeMap::new(),
        application_id: String::new(),
        recording_id: String::new(),
        blueprint_messages: 0,
    };
    for msg in re_log_encoding::DecoderApp::decode_eager(file).unwrap() {
        match msg.unwrap() {
            LogMsg::ArrowMsg(id, m) if id.is_recording() => {
                rec.application_id = id.application_id().to_string();
                rec.recording_id = id.recording_id().to_string();
                let chunk = Chunk::from_arrow_msg(&m).unwrap();
                rec.chunks
                    .entry(chunk.entity_path().to_string())
                    .or_default()
                    .push(chunk);
            }
            LogMsg::ArrowMsg(..) => rec.blueprint_messages += 1,
            _ => {}
        }
    }
    rec
}

impl Recording {
    /// Every temporal row of `component` at entity `path`, as (`step`, its values), in step
    /// order.
    pub fn rows<C: Component>(
        &self,
        path: &str,
        component: ComponentIdentifier,
    ) -> Vec<(i64, Vec<C>)> {
        let mut rows: Vec<(i64, Vec<C>)> = Vec::new();
        for chunk in self.chunks.get(path).into_iter().flatten() {
            if chunk.is_static() {
                continue;
            }
            let steps = chunk.iter_component_indices("step".into(), component);
            let values = chunk.iter_component::<C>(component);
            rows.extend(
                steps
                    .zip(values)
                    .map(|((t, _), v)| (t.as_i64(), v.to_vec())),
            );
        }
        rows.sort_by_key(|r| r.0);
        rows
    }

    /// True when entity `path` has static data.
    pub fn has_static(&self, path: &str) -> bool {
        self.chunks
            .get(path)
            .is_some_and(|c| c.iter().any(Chunk::is_static))
    }

    /// The value of scalar entity `path` at every step it was logged.
    pub fn scalars(&self, path: &str) -> Vec<(i64, f64)> {
        self.rows::<rerun::components::Scalar>(path, rerun::Scalars::descriptor_scalars().component)
            .into_iter()
            .map(|(s, v)| (s, v[0].0 .0))
            .collect()
    }

    /// The sphere centres of every frame, by step, m.
    pub fn frames(&self) -> Vec<(i64, Vec<[f32; 3]>)> {
        self.rows::<rerun::components::Position3D>(
            "/world/particles",
            rerun::Points3D::descriptor_positions().component,
        )
        .into_iter()
        .map(|(s, v)| (s, v.iter().map(|p| p.0 .0).collect()))
        .collect()
    }
}
