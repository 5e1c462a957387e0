//! dhx's integration tests: the command as a user runs it, checked by independent routes
//! (published tables, forward kinematics).

mod batch;
mod cad;
mod check;
mod cli;
mod determinism;
mod gltf_out;
mod harness;
mod hostile;
mod mjcf;
mod published;
mod traces;
mod urdf;
mod xacro;
