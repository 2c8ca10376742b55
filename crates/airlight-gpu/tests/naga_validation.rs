//! Every WGSL module and every variant the host can build, validated by naga
//! on the CPU with exactly the capabilities the device gets (none beyond core
//! WGSL: a stray f64 fails), and written through the SPIR-V, MSL, HLSL and
//! GLSL back ends.

use std::collections::BTreeSet;

use airlight_gpu::shader::{self, compose, SeriesParams, Variant, MODULES};

/// Modules that call functions another module provides (the variant supplies
/// it), validated with a stand-in.
fn context(name: &str) -> &'static [&'static str] {
    match name {
        "airlight" => &[
            "phase_hg",
            "profile_cos_power",
            "profile_cone",
            "profile_table",
            "table_eval",
        ],
        "table" | "profile_table" => &["table_eval"],
        "eval_entry" => &["closed_form"],
        "frame_entry" => &["closed_form"],
        "segment_entry" => &["closed_form"],
        _ => &[],
    }
}

fn header() -> String {
    let v = Variant {
        entry: shader::Entry::Eval,
        phase: shader::PhaseKind::Hg,
        cos_power: true,
        cone: true,
        tabulated: true,
        series: SeriesParams::for_tolerance(1e-6),
    };
    v.header()
}

#[test]
fn every_module_file_is_registered_and_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/shaders");
    let mut files = BTreeSet::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().map(|x| x == "wgsl").unwrap_or(false) {
            files.insert(p.file_stem().unwrap().to_string_lossy().into_owned());
        }
    }
    assert!(!files.is_empty(), "no .wgsl file found in {}", dir.display());
    let registered: BTreeSet<String> = MODULES.iter().map(|m| m.name.to_string()).collect();
    assert_eq!(files, registered, "src/shaders and shader::MODULES disagree");
    let h = header();
    for m in MODULES {
        // the file on disk is the one compiled in
        let disk = std::fs::read_to_string(dir.join(format!("{}.wgsl", m.name))).unwrap();
        assert_eq!(disk, m.source, "{}", m.name);
        let mut roots = vec![m.name];
        roots.extend_from_slice(context(m.name));
        let hdr = if m.name == "airlight" {
            h.clone()
        } else {
            SeriesParams::for_tolerance(1e-6).consts()
        };
        let src = compose(&roots, &hdr).unwrap();
        if let Err(e) = shader::validate(&src) {
            panic!("module {}: {e}", m.name);
        }
    }
    eprintln!("validated {} modules", MODULES.len());
}

fn write_all_backends(name: &str, entry: &str, module: &naga::Module, info: &naga::valid::ModuleInfo) {
    use naga::back::{glsl, hlsl, msl, spv};
    spv::write_vec(module, info, &spv::Options::default(), None).unwrap_or_else(|e| panic!("{name}: SPIR-V: {e}"));
    msl::write_string(module, info, &msl::Options::default(), &msl::PipelineOptions::default())
        .unwrap_or_else(|e| panic!("{name}: MSL: {e}"));
    let mut s = String::new();
    hlsl::Writer::new(&mut s, &hlsl::Options::default(), &hlsl::PipelineOptions::default())
        .write(module, info, None)
        .unwrap_or_else(|e| panic!("{name}: HLSL: {e}"));
    let mut g = String::new();
    let opts = glsl::Options {
        version: glsl::Version::Desktop(430),
        ..Default::default()
    };
    let popts = glsl::PipelineOptions {
        shader_stage: naga::ShaderStage::Compute,
        entry_point: entry.to_string(),
        multiview: None,
    };
    glsl::Writer::new(
        &mut g,
        module,
        info,
        &opts,
        &popts,
        naga::proc::BoundsCheckPolicies::default(),
    )
    .and_then(|mut w| w.write())
    .unwrap_or_else(|e| panic!("{name}: GLSL: {e}"));
}

#[test]
fn every_variant_validates_and_translates() {
    let mut n = 0;
    for tol in [1e-3, 1e-4, 1e-6] {
        for v in Variant::all(SeriesParams::for_tolerance(tol)) {
            let src = v.source().unwrap();
            let (module, info) = shader::validate(&src).unwrap_or_else(|e| panic!("{v:?}: {e}"));
            assert!(module.entry_points.iter().any(|e| e.name == v.entry_point()), "{v:?}");
            write_all_backends(&format!("{v:?}"), v.entry_point(), &module, &info);
            n += 1;
        }
    }
    assert!(n > 0, "no variant found");
    eprintln!("validated and translated {n} variants");
}

/// The frame modules (render pass, air-light pass with the shadow walk) of
/// the scene variants the examples use, through the same back ends (the
/// SPIR-V writer is what wgpu runs on Vulkan).
#[test]
fn frame_sources_validate_and_translate() {
    for (phase, cos_power, cone, tabulated) in [
        (shader::PhaseKind::Isotropic, false, false, false),
        (shader::PhaseKind::Hg, true, true, false),
        (shader::PhaseKind::DoubleHg, true, false, true),
    ] {
        let v = Variant {
            entry: shader::Entry::Eval,
            phase,
            cos_power,
            cone,
            tabulated,
            series: SeriesParams::for_tolerance(1e-4),
        };
        let src = shader::frame_source(v).unwrap();
        let (module, info) = shader::validate(&src).unwrap_or_else(|e| panic!("frame {v:?}: {e}"));
        for entry in ["render_main", "segment_main"] {
            write_all_backends(&format!("frame {v:?} {entry}"), entry, &module, &info);
        }
    }
}

#[test]
fn f64_is_rejected() {
    let src = "fn f(x: f64) -> f64 { return x * 2.0lf; }";
    assert!(shader::validate(src).is_err());
}
