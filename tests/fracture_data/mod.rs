//! Shared helpers of the fracture integration tests: the thesis table of the C mixes.
#![allow(dead_code)]

use std::collections::HashMap;

/// Path of a thesis table in the repository's own `data/` (tests/data_drift.rs checks the copy).
pub fn data_csv(name: &str) -> String {
    format!("{}/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// One row of fracture_c_mixes.csv (Tables 6.1-6.6).
pub struct Mix {
    pub name: String,
    fields: HashMap<String, String>,
}

impl Mix {
    pub fn get(&self, column: &str) -> f64 {
        self.fields[column].parse().unwrap_or_else(|_| panic!("{column} of {}", self.name))
    }

    /// Half a unit in the last printed digit of `column` (the rounding of the thesis table).
    pub fn half_ulp(&self, column: &str) -> f64 {
        let text = &self.fields[column];
        let decimals = text.split_once('.').map_or(0, |(_, d)| d.len());
        0.5 * 10f64.powi(-(decimals as i32))
    }
}

pub fn c_mixes() -> Vec<Mix> {
    let mut reader = csv::Reader::from_path(data_csv("fracture_c_mixes.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            let fields: HashMap<String, String> =
                headers.iter().zip(r.iter()).map(|(h, v)| (h.to_string(), v.to_string())).collect();
            Mix { name: fields["mix"].clone(), fields }
        })
        .collect()
}

/// The Table 6.5 law of a mix in SI (a1, a2 are printed per mm, w in mm, f_ct in MPa).
pub fn table_6_5_law(mix: &Mix) -> scc::fracture::BilinearLaw {
    let a2 = mix.get("a2_per_mm") * 1e3;
    let w_c = mix.get("wc_mm") * 1e-3;
    scc::fracture::BilinearLaw::new(
        mix.get("fct_mpa") * 1e6,
        mix.get("a1_per_mm") * 1e3,
        a2,
        a2 * w_c,
    )
    .unwrap()
}

/// The 100 x 100 x 400 mm beam of §6.3.1 with relative notch depth `notch_ratio`.
pub fn thesis_beam(mix: &Mix, notch_ratio: f64) -> scc::fracture::Beam {
    let depth = mix.get("beam_depth_mm") * 1e-3;
    scc::fracture::Beam::new(
        depth,
        mix.get("beam_width_mm") * 1e-3,
        mix.get("span_mm") * 1e-3,
        notch_ratio * depth,
        0.0,
    )
    .unwrap()
}
