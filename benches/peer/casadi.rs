//! The benchmark peer: CasADi's generated C for the same bundle as `evaluate`
//! (benches/casadi_peer.py, which `sh benches/peers.sh` runs, writes it to
//! target/casadi), compiled here with `cc` into a shared library and called through
//! CasADi's C API. The one place with `unsafe`: FFI.

use std::path::{Path, PathBuf};
use std::process::Command;

type Entry = unsafe extern "C" fn(*const *const f64, *mut *mut f64, *mut i64, *mut f64, i32) -> i32;
type Sparsity = unsafe extern "C" fn(i64) -> *const i64;
type Work = unsafe extern "C" fn(*mut i64, *mut i64, *mut i64, *mut i64) -> i32;

/// The compiled peer library.
pub struct Casadi {
    lib: libloading::Library,
    /// The C compiler's flags, to print beside the figures.
    pub cflags: String,
}

/// One generated function with its work arrays.
pub struct Bundle {
    entry: Entry,
    iw: Vec<i64>,
    w: Vec<f64>,
    out: Vec<f64>,
}

impl Casadi {
    /// Compiles target/casadi/*.c (once per set of flags) and loads it; `Err` says why
    /// the peer is skipped.
    pub fn load() -> Result<Casadi, String> {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/casadi");
        let mut sources: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map_err(|_| format!("no {} (run sh benches/peers.sh)", dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "c"))
            .collect();
        sources.sort();
        if sources.is_empty() {
            return Err(format!("no C files in {}", dir.display()));
        }
        // the same target as the Rust side: native when rustc was told target-cpu=native
        let native = cfg!(target_feature = "avx2") && cfg!(target_feature = "fma");
        let cflags = if native { "-O3 -march=native" } else { "-O3" };
        let lib_path = dir.join(if native {
            "libpeer_native.so"
        } else {
            "libpeer.so"
        });
        let newest = sources
            .iter()
            .filter_map(|p| p.metadata().and_then(|m| m.modified()).ok())
            .max();
        let built = lib_path.metadata().and_then(|m| m.modified()).ok();
        if built.is_none() || built < newest {
            eprintln!("compiling the CasADi peer with cc {cflags} …");
            let status = Command::new("cc")
                .args(cflags.split(' '))
                .args(["-shared", "-fPIC", "-o"])
                .arg(&lib_path)
                .args(&sources)
                .status()
                .map_err(|e| format!("cc: {e}"))?;
            if !status.success() {
                return Err(format!("cc failed: {status}"));
            }
        }
        // SAFETY: the library is CasADi-generated C with no initialisers.
        let lib = unsafe { libloading::Library::new(&lib_path) }.map_err(|e| e.to_string())?;
        Ok(Casadi {
            lib,
            cflags: cflags.into(),
        })
    }

    /// The bundle of `name` (e.g. "position_7"), `len` outputs.
    pub fn bundle(&self, name: &str, len: usize) -> Option<Bundle> {
        let sym = format!("casadi_{name}");
        // SAFETY: the symbols have the signatures of CasADi's C API (casadi_int = long long).
        unsafe {
            let entry: Entry = *self.lib.get::<Entry>(sym.as_bytes()).ok()?;
            let work: Work = *self
                .lib
                .get::<Work>(format!("{sym}_work").as_bytes())
                .ok()?;
            let sparsity: Sparsity = *self
                .lib
                .get::<Sparsity>(format!("{sym}_sparsity_out").as_bytes())
                .ok()?;
            // dense column: {rows, 1, 1}
            let s = std::slice::from_raw_parts(sparsity(0), 3);
            if s != [len as i64, 1, 1] {
                return None;
            }
            let (mut a, mut r, mut iw, mut w) = (0i64, 0i64, 0i64, 0i64);
            work(&mut a, &mut r, &mut iw, &mut w);
            if a != 1 || r != 1 {
                return None;
            }
            Some(Bundle {
                entry,
                iw: vec![0; iw as usize],
                w: vec![0.0; w as usize],
                out: vec![0.0; len],
            })
        }
    }
}

impl Bundle {
    /// Evaluates at `q`; the outputs in benches/casadi_peer.py's layout.
    pub fn call(&mut self, q: &[f64]) -> &[f64] {
        let arg = [q.as_ptr()];
        let mut res = [self.out.as_mut_ptr()];
        // SAFETY: one input of n doubles and one dense output of `out.len()` doubles, as
        // generated; the work arrays have the sizes `_work` asked for.
        unsafe {
            (self.entry)(
                arg.as_ptr(),
                res.as_mut_ptr(),
                self.iw.as_mut_ptr(),
                self.w.as_mut_ptr(),
                0,
            );
        }
        &self.out
    }
}
