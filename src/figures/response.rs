//! Figs. 3 and 5-10: responses at one speed (time histories, spectra, sections).
use super::{Ctx, Rendered};
use anyhow::{bail, Result};

macro_rules! pending {
    ($($name:ident),*) => {$(
        pub fn $name(_ctx: &Ctx) -> Result<Rendered> {
            bail!("waiting for analysis::steady")
        }
    )*};
}
pending!(fig03, fig05, fig06, fig07, fig08, fig09, fig10);
