//! Figs. 4, 11-13 and the sweeps beyond the paper.
use super::{Ctx, Rendered};
use anyhow::{bail, Result};

macro_rules! pending {
    ($($name:ident),*) => {$(
        pub fn $name(_ctx: &Ctx) -> Result<Rendered> {
            bail!("waiting for analysis::sweep")
        }
    )*};
}
pending!(fig04, fig11, fig12, fig13, fig14, fig15, fig16);
