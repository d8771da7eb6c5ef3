//! The second benchmark peer: Pinocchio's frame Jacobian and kinematic Hessian of a planar
//! revolute chain (benches/peer/pinocchio.cpp), compiled here with `c++ -O3 -march=native
//! -DNDEBUG` against the headers of the `pin` wheel and called through its C shim. FFI
//! is the one place with `unsafe`.
//!
//! Where Pinocchio is found: `NULLSPACE_PINOCCHIO_PREFIX` (a folder with
//! `include/pinocchio` and Eigen under `include/eigen3`), else the `cmeel.prefix` of the
//! virtual environment `benches/peers.sh` makes in target/peers.

use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::process::Command;

type New = unsafe extern "C" fn(i32, *const f64) -> *mut c_void;
type Free = unsafe extern "C" fn(*mut c_void);
type Call = unsafe extern "C" fn(*mut c_void, *const f64);
type Get = unsafe extern "C" fn(*const c_void) -> *const f64;

/// The compiled shim.
pub struct Pinocchio {
    lib: libloading::Library,
    /// Where the headers came from, to print beside the figures.
    pub prefix: PathBuf,
}

/// One chain: Pinocchio's `Model` and `Data` behind the shim's handle.
pub struct Chain<'a> {
    handle: *mut c_void,
    n: usize,
    free: libloading::Symbol<'a, Free>,
    jacobian: libloading::Symbol<'a, Call>,
    jacobian_hessian: libloading::Symbol<'a, Call>,
    get_jacobian: libloading::Symbol<'a, Get>,
    get_hessian: libloading::Symbol<'a, Get>,
}

/// The C++ compiler's flags: the issue's, the same on every machine.
pub const CXXFLAGS: &str = "-std=c++17 -O3 -march=native -DNDEBUG";

fn prefix() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os("NULLSPACE_PINOCCHIO_PREFIX") {
        return Ok(PathBuf::from(p));
    }
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/peers/lib");
    let found = std::fs::read_dir(&lib).ok().and_then(|entries| {
        entries
            .filter_map(|e| e.ok())
            .map(|e| e.path().join("site-packages/cmeel.prefix"))
            .find(|p| p.join("include/pinocchio").is_dir())
    });
    found.ok_or_else(|| {
        format!(
            "no Pinocchio headers in {} (run sh benches/peers.sh, or set NULLSPACE_PINOCCHIO_PREFIX)",
            lib.display()
        )
    })
}

impl Pinocchio {
    /// Compiles the shim (once; about a minute, Pinocchio being header-only templates)
    /// and loads it; `Err` says why the peer is skipped.
    pub fn load() -> Result<Pinocchio, String> {
        let prefix = prefix()?;
        let eigen = [prefix.join("include/eigen3"), "/usr/include/eigen3".into()]
            .into_iter()
            .find(|p| p.join("Eigen").is_dir())
            .ok_or("no Eigen headers (pip install cmeel-eigen, or libeigen3-dev)")?;
        let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("peer/pinocchio.cpp");
        let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/peers");
        std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
        let lib_path = out.join("libpinocchio_peer.so");
        let modified = |p: &Path| p.metadata().and_then(|m| m.modified()).ok();
        if modified(&lib_path).is_none() || modified(&lib_path) < modified(&source) {
            eprintln!("compiling the Pinocchio peer with c++ {CXXFLAGS} (about a minute) …");
            let status = Command::new("c++")
                .args(CXXFLAGS.split(' '))
                // the definitions of Pinocchio's CMake target pinocchio_headers
                .args([
                    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
                    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
                    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
                    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
                    "-shared",
                    "-fPIC",
                ])
                .arg(format!("-I{}", prefix.join("include").display()))
                .arg(format!("-I{}", eigen.display()))
                .arg(&source)
                .arg("-o")
                .arg(&lib_path)
                .status()
                .map_err(|e| format!("c++: {e}"))?;
            if !status.success() {
                return Err(format!("c++ failed: {status}"));
            }
        }
        // SAFETY: the shim has no initialisers beyond the C++ runtime's.
        let lib = unsafe { libloading::Library::new(&lib_path) }.map_err(|e| e.to_string())?;
        Ok(Pinocchio { lib, prefix })
    }

    /// A chain of revolute joints with link lengths `a`.
    pub fn chain(&self, a: &[f64]) -> Result<Chain<'_>, String> {
        // SAFETY: the symbols have the signatures declared in pinocchio.cpp.
        unsafe {
            let sym = |name: &str| self.lib.get::<Call>(name.as_bytes());
            let get = |name: &str| self.lib.get::<Get>(name.as_bytes());
            let new = self
                .lib
                .get::<New>(b"pin_arm_new")
                .map_err(|e| e.to_string())?;
            let e = |e: libloading::Error| e.to_string();
            Ok(Chain {
                handle: new(a.len() as i32, a.as_ptr()),
                n: a.len(),
                free: self.lib.get::<Free>(b"pin_arm_free").map_err(e)?,
                jacobian: sym("pin_jacobian").map_err(e)?,
                jacobian_hessian: sym("pin_jacobian_hessian").map_err(e)?,
                get_jacobian: get("pin_arm_jacobian").map_err(e)?,
                get_hessian: get("pin_arm_hessian").map_err(e)?,
            })
        }
    }
}

impl Chain<'_> {
    /// (a) `computeFrameJacobian` (LOCAL_WORLD_ALIGNED) at `q`.
    pub fn jacobian(&mut self, q: &[f64]) {
        assert_eq!(q.len(), self.n);
        // SAFETY: the handle is live and q holds n doubles.
        unsafe { (self.jacobian)(self.handle, q.as_ptr()) }
    }

    /// (b) `computeJointJacobians` + `computeJointKinematicHessians` + `getFrameJacobian`
    /// + `getFrameKinematicHessian` (LOCAL_WORLD_ALIGNED) at `q`.
    pub fn jacobian_hessian(&mut self, q: &[f64]) {
        assert_eq!(q.len(), self.n);
        // SAFETY: as above.
        unsafe { (self.jacobian_hessian)(self.handle, q.as_ptr()) }
    }

    /// The last Jacobian's entry (row i of x, y, z, ωx, ωy, ωz; column j).
    pub fn j(&self, i: usize, j: usize) -> f64 {
        // SAFETY: the shim's J is 6×n, column-major, alive with the handle.
        unsafe { *(self.get_jacobian)(self.handle).add(i + 6 * j) }
    }

    /// The last kinematic Hessian's entry ∂J_ij/∂q_k.
    pub fn h(&self, i: usize, j: usize, k: usize) -> f64 {
        // SAFETY: the shim's tensor is 6×n×n, column-major.
        unsafe { *(self.get_hessian)(self.handle).add(i + 6 * (j + self.n * k)) }
    }
}

impl Drop for Chain<'_> {
    fn drop(&mut self) {
        // SAFETY: the handle came from pin_arm_new and is freed once.
        unsafe { (self.free)(self.handle) }
    }
}
