//! slitflow: a discrete element method (DEM) simulator for dry granular flows against slit
//! dams, reproducing Gong et al. (2021), "Discrete element analysis of dry granular flow impact
//! on slit dams", Landslides 18:1143-1152.
//!
//! One step runs the stages in the order written once in [`simulation::step`]: detect,
//! forces, integrate, measure. The contact law lives in [`contact::law`], its geometric kernels
//! in [`contact::kernel`], the candidate-pair search in [`detection`], the integrator in
//! [`dynamics`], the energy budget in [`energy`]. SI units throughout.

pub mod assembly;
pub mod bench;
pub mod body;
pub mod checkpoint;
pub mod cli;
pub mod compare;
pub mod contact;
pub mod detection;
pub mod dynamics;
pub mod energy;
pub mod engine;
pub mod error;
pub mod flume;
pub mod geometry;
pub mod material;
pub mod math;
pub mod measure;
pub mod output;
pub mod parallel;
pub mod plot;
pub mod record;
pub mod run;
pub mod scenario;
pub mod simulation;
pub mod study;
pub mod timestep;
