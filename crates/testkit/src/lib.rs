//! Test fixtures for dhx (a dev-dependency only, never published): robot parts generated
//! from DH tables, with the features real CAD exports have (bores, shafts, flanges, bolt
//! circles, chamfers, fillets, noise), written as binary STL or as a GLB assembly through
//! `dhx-annotate`'s glTF writer.

mod assemblies;

pub use assemblies::*;
