//! `scc-fmu`: packs the FMU archives from the cdylib and the reviewed modelDescription.xml
//! sources (fmu.md "archive layout"), refusing to pack an XML that disagrees with the
//! variables the binary serves.
//!
//! ```text
//! scc-fmu --xml modelDescription/fmi2.xml --binary target/release/libscc.so --out fmu/SccLBox.fmu
//! scc-fmu --describe modelDescription     # rewrite fmi2.xml and fmi3.xml from the tables
//! ```
//! The FMI version (and so the platform folder: `linux64` for FMI 2, `x86_64-linux` for FMI 3)
//! is read from the XML. Sources are not included: the binary is built from Rust, which an
//! importer's C toolchain cannot compile.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use scc::fmi::{description, instance::LOG_CATEGORIES, served};
use zip::write::SimpleFileOptions;

#[derive(Parser)]
#[command(
    name = "scc-fmu",
    version,
    about = "Pack libscc into an FMU archive (FMI 2.0 or 3.0 Co-Simulation)"
)]
struct Args {
    /// The modelDescription.xml source (modelDescription/fmi2.xml or fmi3.xml).
    #[arg(long, required_unless_present = "describe")]
    xml: Option<PathBuf>,
    /// The built shared library (target/release/libscc.so).
    #[arg(long, required_unless_present = "describe")]
    binary: Option<PathBuf>,
    /// Output archive (fmu/SccLBox.fmu or fmu/SccLBox-fmi3.fmu).
    #[arg(long, required_unless_present = "describe")]
    out: Option<PathBuf>,
    /// Instead of packing, write fmi2.xml and fmi3.xml of the served model into this folder
    /// from the apparatus's tables (review the diff, then commit them).
    #[arg(long, conflicts_with_all = ["xml", "binary", "out"])]
    describe: Option<PathBuf>,
}

fn describe(dir: &std::path::Path) -> Result<(), String> {
    use scc::fmi::xml::{FmiVersion, model_description};
    for model in served::SERVED {
        for (version, file) in
            [(FmiVersion::Two, model.xml_file(2)), (FmiVersion::Three, model.xml_file(3))]
        {
            let path = dir.join(file);
            std::fs::write(&path, model_description(model, version))
                .map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {} ({})", path.display(), model.identifier);
        }
    }
    Ok(())
}

fn documentation(desc: &description::ModelDescription, model: &served::ServedModel) -> String {
    let mut rows = String::new();
    for v in &desc.variables {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.causality,
            v.unit.as_deref().unwrap_or("-"),
            v.start.as_deref().unwrap_or("")
        ));
    }
    format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{id}</title></head><body>\n\
         <h1>{id}</h1>\n<p>{about}.</p>\n\
         <p>FMI {ver} Co-Simulation. Input changes take effect at the next communication point,\n\
         so outputs read at t(k+1) reflect inputs set at t(k). Invalid values are refused with an\n\
         error status and a logged message.</p>\n\
         <table border=\"1\"><tr><th>variable</th><th>causality</th><th>unit</th><th>start</th></tr>\n{rows}</table>\n\
         <p>Built by libscc (Rust). The variables are those of docs/contracts/fmu.md.</p></body></html>\n",
        id = desc.model_identifier,
        about = model.description.split_whitespace().collect::<Vec<_>>().join(" "),
        ver = desc.fmi_version
    )
}

fn pack(args: &Args) -> Result<(), String> {
    if let Some(dir) = &args.describe {
        return describe(dir);
    }
    let (Some(xml_path), Some(binary_path), Some(out)) = (&args.xml, &args.binary, &args.out)
    else {
        return Err("--xml, --binary and --out are required to pack".into());
    };
    let xml =
        std::fs::read_to_string(xml_path).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let desc = description::parse(&xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
    let served = served::model(&desc.token)
        .ok_or_else(|| format!("the library serves no model with token {}", desc.token))?;
    let model = (served.factory)();
    let categories: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
    let problems = description::check(
        &desc,
        &desc.token,
        served.identifier,
        model.variables(),
        model.arrays(),
        &categories,
    );
    if !problems.is_empty() {
        return Err(format!(
            "{} disagrees with the binary:\n  {}",
            xml_path.display(),
            problems.join("\n  ")
        ));
    }
    let platform = match desc.fmi_version.as_str() {
        "2.0" => "linux64",
        v if v.starts_with("3.") => "x86_64-linux",
        v => return Err(format!("unsupported fmiVersion {v}")),
    };
    let binary =
        std::fs::read(binary_path).map_err(|e| format!("{}: {e}", binary_path.display()))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflate = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let docs = documentation(&desc, served);
    let entries: [(String, &[u8], SimpleFileOptions); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes(), deflate),
        (
            format!("binaries/{platform}/{}.so", served.identifier),
            &binary,
            deflate.unix_permissions(0o755),
        ),
        ("documentation/index.html".into(), docs.as_bytes(), deflate),
    ];
    for (name, bytes, options) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    println!(
        "wrote {} (FMI {}, {} variables)",
        out.display(),
        desc.fmi_version,
        desc.variables.len()
    );
    Ok(())
}

fn main() -> ExitCode {
    match pack(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
