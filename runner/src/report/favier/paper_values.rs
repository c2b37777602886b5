//! The fitted parameters that Favier quotes (Fig. 2 and Fig. 5a captions), compared with this
//! run's fits.

use engine::stats::FitModel;

/// A value that the paper quotes, as it prints it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperValue {
    pub parameter: &'static str,
    pub value: f64,
    /// As printed in the caption that is compared.
    pub printed: &'static str,
    /// Where it is printed, and other digits the text gives.
    pub source: &'static str,
}

const fn pv(
    parameter: &'static str,
    value: f64,
    printed: &'static str,
    source: &'static str,
) -> PaperValue {
    PaperValue {
        parameter,
        value,
        printed,
        source,
    }
}

/// Values that Favier quotes for a law, flow and contact setting (Fig. 2 and Fig. 5a captions).
pub fn paper_values(model: FitModel, flow: &str, contact: bool) -> Option<Vec<PaperValue>> {
    const F2A: &str = "Fig. 2a caption";
    const F2B: &str = "Fig. 2b caption";
    Some(match (model, flow, contact) {
        (FitModel::GammaExponential, "L7", true) => vec![
            pv("alpha", 2.6e-3, "2.6×10⁻³", F2A),
            pv("beta", 9.6e4, "9.6×10⁴", F2A),
        ],
        (FitModel::GammaExponential, "L11", true) => vec![
            pv("alpha", 1.4e-3, "1.4×10⁻³", F2A),
            pv("beta", 2.4e4, "2.4×10⁴", F2A),
        ],
        (FitModel::GammaExponential, "111", true) => vec![
            pv("alpha", 4.2e-4, "4.2×10⁻⁴", F2A),
            pv("beta", 2.1e4, "2.1×10⁴", F2A),
        ],
        (FitModel::LengthPowerLaw, "L7", true) => vec![
            pv(
                "lambda_c",
                2.1,
                "2.1",
                "Fig. 2b and 5a captions (the text of Sec. III C gives 2.07; 2.1 is compared)",
            ),
            pv(
                "delta",
                2.9,
                "2.9",
                "Fig. 2b and 5a captions (the text of Sec. III C gives 2.88; 2.9 is compared)",
            ),
        ],
        (FitModel::LengthPowerLaw, "L11", true) => {
            vec![
                pv("lambda_c", 1.6, "1.6", F2B),
                pv("delta", 4.2, "4.2", F2B),
            ]
        }
        (FitModel::LengthPowerLaw, "111", true) => {
            vec![
                pv("lambda_c", 1.8, "1.8", F2B),
                pv("delta", 2.8, "2.8", F2B),
            ]
        }
        (FitModel::LengthPowerLaw, "L7", false) => vec![
            pv("lambda_c", 2.35, "2.35", "Fig. 5a caption, without contact"),
            pv("delta", 1.98, "1.98", "Fig. 5a caption, without contact"),
        ],
        _ => return None,
    })
}
