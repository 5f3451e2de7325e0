//! The files both render benchmarks time: the six Nehab "timings" files and
//! the tiger, relative to `../shared/corpus`.

pub const FILES: [&str; 7] = [
    "nehab/nehab_blender.svg",
    "nehab/nehab_lorenz.svg",
    "nehab/nehab_roads.svg",
    "nehab/nehab_spiral.svg",
    "nehab/nehab_spirograph.svg",
    "nehab/nehab_waves.svg",
    "tiger.svg",
];
