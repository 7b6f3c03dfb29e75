//! The network's parameters by name (a stable order), their seeded initialisation, Adam with
//! its moments, global-norm gradient clipping, and safetensors files.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use candle_core::backprop::GradStore;
use candle_core::{Device, Tensor, Var};
use rand::Rng;
use spp_benchmark::StreamRng;

use super::PpoError;

/// Named trainable tensors.
#[derive(Default)]
pub struct Params {
    vars: BTreeMap<String, Var>,
}

impl Params {
    /// Adds a `rows x cols` weight, uniform in +/- `gain * sqrt(3 / cols)` (LeCun-uniform
    /// scaled by `gain`), and a zero bias of `rows`; returns (weight, bias).
    pub fn linear(
        &mut self,
        name: &str,
        cols: usize,
        rows: usize,
        gain: f32,
        rng: &mut StreamRng,
    ) -> Result<(Tensor, Tensor), PpoError> {
        let bound = gain * (3.0 / cols as f32).sqrt();
        let w: Vec<f32> = (0..rows * cols).map(|_| rng.random_range(-bound..=bound)).collect();
        let w = Var::from_vec(w, (rows, cols), &Device::Cpu)?;
        let b = Var::from_vec(vec![0f32; rows], rows, &Device::Cpu)?;
        let out = (w.as_tensor().clone(), b.as_tensor().clone());
        self.vars.insert(format!("{name}.weight"), w);
        self.vars.insert(format!("{name}.bias"), b);
        Ok(out)
    }

    /// Adds a layer norm's gain (ones) and bias (zeros) of `dim`; returns (gain, bias).
    pub fn norm(&mut self, name: &str, dim: usize) -> Result<(Tensor, Tensor), PpoError> {
        let g = Var::from_vec(vec![1f32; dim], dim, &Device::Cpu)?;
        let b = Var::from_vec(vec![0f32; dim], dim, &Device::Cpu)?;
        let out = (g.as_tensor().clone(), b.as_tensor().clone());
        self.vars.insert(format!("{name}.gain"), g);
        self.vars.insert(format!("{name}.bias"), b);
        Ok(out)
    }

    /// Adds an embedding table `rows x cols`, uniform in +/- 1.
    pub fn table(
        &mut self,
        name: &str,
        rows: usize,
        cols: usize,
        rng: &mut StreamRng,
    ) -> Result<Tensor, PpoError> {
        let w: Vec<f32> = (0..rows * cols).map(|_| rng.random_range(-1.0..=1.0)).collect();
        let w = Var::from_vec(w, (rows, cols), &Device::Cpu)?;
        let out = w.as_tensor().clone();
        self.vars.insert(format!("{name}.table"), w);
        Ok(out)
    }

    /// Adds a convolution kernel `cout x cin x k x k` (He-uniform) and a zero bias.
    pub fn conv(
        &mut self,
        name: &str,
        cin: usize,
        cout: usize,
        k: usize,
        rng: &mut StreamRng,
    ) -> Result<(Tensor, Tensor), PpoError> {
        let fan_in = cin * k * k;
        let bound = (6.0 / fan_in as f32).sqrt();
        let w: Vec<f32> = (0..cout * fan_in).map(|_| rng.random_range(-bound..=bound)).collect();
        let w = Var::from_vec(w, (cout, cin, k, k), &Device::Cpu)?;
        let b = Var::from_vec(vec![0f32; cout], cout, &Device::Cpu)?;
        let out = (w.as_tensor().clone(), b.as_tensor().clone());
        self.vars.insert(format!("{name}.weight"), w);
        self.vars.insert(format!("{name}.bias"), b);
        Ok(out)
    }

    /// Every parameter, in name order.
    pub fn iter(&self) -> impl Iterator<Item = (&String, &Var)> {
        self.vars.iter()
    }

    /// Writes the parameters to a safetensors file.
    pub fn save(&self, path: &Path) -> Result<(), PpoError> {
        let map: HashMap<String, Tensor> =
            self.vars.iter().map(|(k, v)| (k.clone(), v.as_tensor().clone())).collect();
        candle_core::safetensors::save(&map, path)?;
        Ok(())
    }

    /// Loads a file written by [`Params::save`]; names and shapes must match.
    pub fn load(&self, path: &Path) -> Result<(), PpoError> {
        let map = candle_core::safetensors::load(path, &Device::Cpu)?;
        set_all(&self.vars, &map, path)
    }
}

fn set_all(
    vars: &BTreeMap<String, Var>,
    map: &HashMap<String, Tensor>,
    path: &Path,
) -> Result<(), PpoError> {
    for (name, var) in vars {
        let t = map.get(name).ok_or_else(|| {
            PpoError::Checkpoint(format!("{}: no tensor `{name}`", path.display()))
        })?;
        if t.dims() != var.dims() {
            return Err(PpoError::Checkpoint(format!(
                "{}: `{name}` has shape {:?}, the network needs {:?} (another task or config?)",
                path.display(),
                t.dims(),
                var.dims()
            )));
        }
        var.set(t)?;
    }
    if map.len() != vars.len() {
        return Err(PpoError::Checkpoint(format!(
            "{}: {} tensors, the network has {}",
            path.display(),
            map.len(),
            vars.len()
        )));
    }
    Ok(())
}

/// Adam (no weight decay) with bias correction; its moments are saved with the weights.
pub struct Adam {
    m: BTreeMap<String, Var>,
    v: BTreeMap<String, Var>,
    /// Updates taken.
    pub t: u64,
    beta1: f64,
    beta2: f64,
    eps: f64,
}

impl Adam {
    /// Zero moments for `params` (PPO's usual eps 1e-5).
    pub fn new(params: &Params) -> Result<Self, PpoError> {
        let zeros = |v: &Var| Var::zeros(v.dims(), candle_core::DType::F32, &Device::Cpu);
        let mut m = BTreeMap::new();
        let mut s = BTreeMap::new();
        for (k, var) in params.iter() {
            m.insert(k.clone(), zeros(var)?);
            s.insert(k.clone(), zeros(var)?);
        }
        Ok(Self { m, v: s, t: 0, beta1: 0.9, beta2: 0.999, eps: 1e-5 })
    }

    /// Clips the gradients to global norm `max_norm`, then takes one step at `lr`; returns the
    /// norm before clipping.
    pub fn step(
        &mut self,
        params: &Params,
        grads: &GradStore,
        lr: f64,
        max_norm: f32,
    ) -> Result<f32, PpoError> {
        let mut sq = 0f32;
        for (_, var) in params.iter() {
            if let Some(g) = grads.get(var.as_tensor()) {
                sq += g.sqr()?.sum_all()?.to_scalar::<f32>()?;
            }
        }
        let norm = sq.sqrt();
        let scale = if norm > max_norm { f64::from(max_norm / (norm + 1e-6)) } else { 1.0 };
        self.t += 1;
        let t = self.t as i32;
        let (c1, c2) = (1.0 - self.beta1.powi(t), 1.0 - self.beta2.powi(t));
        for (name, var) in params.iter() {
            let Some(g) = grads.get(var.as_tensor()) else { continue };
            let g = (g * scale)?;
            let m = &self.m[name];
            let v = &self.v[name];
            let m_new = ((m.as_tensor() * self.beta1)? + (&g * (1.0 - self.beta1))?)?;
            let v_new = ((v.as_tensor() * self.beta2)? + (g.sqr()? * (1.0 - self.beta2))?)?;
            let m_hat = (&m_new / c1)?;
            let v_hat = (&v_new / c2)?;
            let update = (m_hat / (v_hat.sqrt()? + self.eps)?)?;
            var.set(&(var.as_tensor() - (update * lr)?)?)?;
            m.set(&m_new)?;
            v.set(&v_new)?;
        }
        Ok(norm)
    }

    /// Writes both moments to a safetensors file.
    pub fn save(&self, path: &Path) -> Result<(), PpoError> {
        let mut map: HashMap<String, Tensor> = HashMap::new();
        for (k, v) in &self.m {
            map.insert(format!("m.{k}"), v.as_tensor().clone());
        }
        for (k, v) in &self.v {
            map.insert(format!("v.{k}"), v.as_tensor().clone());
        }
        candle_core::safetensors::save(&map, path)?;
        Ok(())
    }

    /// Loads moments written by [`Adam::save`].
    pub fn load(&mut self, path: &Path) -> Result<(), PpoError> {
        let map = candle_core::safetensors::load(path, &Device::Cpu)?;
        let pick = |prefix: &str| -> HashMap<String, Tensor> {
            map.iter()
                .filter_map(|(k, t)| k.strip_prefix(prefix).map(|n| (n.to_string(), t.clone())))
                .collect()
        };
        set_all(&self.m, &pick("m."), path)?;
        set_all(&self.v, &pick("v."), path)
    }
}
