//! The WGSL sources, how they are composed into modules, and the compute kernels built from them
//! (a pipeline with an explicit bind group layout and its one bind group).

use anyhow::Context as _;

use super::context::GpuContext;

/// `shaders/common.wgsl`: the run's constants, the dispatch index, the cell grid.
pub const COMMON_WGSL: &str = include_str!("../../../shaders/common.wgsl");
/// `shaders/cells.wgsl`: the neighbour search over the cell grid (the modules that declare the
/// cell starts).
pub const CELLS_WGSL: &str = include_str!("../../../shaders/cells.wgsl");
/// `shaders/pair.wgsl`: the pair terms of [`crate::physics::pair`], pure functions.
pub const PAIR_WGSL: &str = include_str!("../../../shaders/pair.wgsl");
/// `shaders/grid.wgsl`: histogram, scatter, reorder.
pub const GRID_WGSL: &str = include_str!("../../../shaders/grid.wgsl");
/// `shaders/scan.wgsl`: the prefix sum.
pub const SCAN_WGSL: &str = include_str!("../../../shaders/scan.wgsl");
/// `shaders/forces.wgsl`: pressures and the neighbour passes.
pub const FORCES_WGSL: &str = include_str!("../../../shaders/forces.wgsl");
/// `shaders/reduce.wgsl`: the maxima of the dt rule.
pub const REDUCE_WGSL: &str = include_str!("../../../shaders/reduce.wgsl");
/// `shaders/integrate.wgsl`: Verlet and symplectic updates, exclusion.
pub const INTEGRATE_WGSL: &str = include_str!("../../../shaders/integrate.wgsl");
/// `shaders/bodies.wgsl`: moving boundaries.
pub const BODIES_WGSL: &str = include_str!("../../../shaders/bodies.wgsl");

/// `shaders/mdbc.wgsl`: the mDBC ghost-node fit of the wall densities.
pub const MDBC_WGSL: &str = include_str!("../../../shaders/mdbc.wgsl");

/// `shaders/shifting_adv.wgsl`: advanced shifting (detection, umbrella test, pre-loop, ALE terms).
pub const SHIFTING_ADV_WGSL: &str = include_str!("../../../shaders/shifting_adv.wgsl");

/// `shaders/accinput.wgsl`: the accelerations of `<accinputs>`.
pub const ACCINPUT_WGSL: &str = include_str!("../../../shaders/accinput.wgsl");

/// Threads per workgroup of the particle kernels (`WG` of common.wgsl).
pub const WG: u32 = 128;

/// How a kernel sees a buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// A uniform buffer.
    Uniform,
    /// A read-only storage buffer.
    Read,
    /// A read-write storage buffer.
    Write,
}

/// A compiled entry point with its bind group.
pub struct Kernel {
    /// The entry point, with the terms it was specialised for.
    pub name: String,
    /// Threads per workgroup.
    pub wg: u32,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
}

/// Compiles the concatenation of `parts` as one module, reporting WGSL errors as errors.
pub fn module(ctx: &GpuContext, label: &str, parts: &[&str]) -> anyhow::Result<wgpu::ShaderModule> {
    let source = parts.join("\n");
    let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let m = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
    if let Some(e) = pollster::block_on(scope.pop()) {
        anyhow::bail!("compiling the shader module {label}: {e}");
    }
    Ok(m)
}

/// Builds the kernel `entry` of `module` with its override `constants`, binding each buffer of
/// `bindings` at its number with its access.
pub fn kernel(
    ctx: &GpuContext,
    module: &wgpu::ShaderModule,
    entry: &str,
    name: String,
    wg: u32,
    constants: &[(&str, f64)],
    bindings: &[(u32, Access, &wgpu::Buffer)],
) -> anyhow::Result<Kernel> {
    let dev = &ctx.device;
    let scope = dev.push_error_scope(wgpu::ErrorFilter::Validation);
    let layout_entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
        .iter()
        .map(|&(binding, access, _)| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: match access {
                    Access::Uniform => wgpu::BufferBindingType::Uniform,
                    Access::Read => wgpu::BufferBindingType::Storage { read_only: true },
                    Access::Write => wgpu::BufferBindingType::Storage { read_only: false },
                },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    let bgl = dev.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(entry),
        entries: &layout_entries,
    });
    let layout = dev.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(entry),
        bind_group_layouts: &[Some(&bgl)],
        immediate_size: 0,
    });
    let pipeline = dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(&layout),
        module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions {
            constants,
            zero_initialize_workgroup_memory: true,
        },
        cache: None,
    });
    let entries: Vec<wgpu::BindGroupEntry> = bindings
        .iter()
        .map(|&(binding, _, buffer)| wgpu::BindGroupEntry {
            binding,
            resource: buffer.as_entire_binding(),
        })
        .collect();
    let bind_group = dev.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(entry),
        layout: &bgl,
        entries: &entries,
    });
    if let Some(e) = pollster::block_on(scope.pop()) {
        anyhow::bail!("building the GPU kernel {entry}: {e}");
    }
    Ok(Kernel {
        name,
        wg,
        pipeline,
        bind_group,
    })
}

/// The (x, y) workgroup counts that cover `threads` threads of `wg` per workgroup within the
/// per-dimension limit `max_dim`.
pub fn workgroups(threads: u32, wg: u32, max_dim: u32) -> (u32, u32) {
    let groups = threads.div_ceil(wg).max(1);
    if groups <= max_dim {
        (groups, 1)
    } else {
        let y = groups.div_ceil(max_dim);
        (groups.div_ceil(y), y)
    }
}

impl Kernel {
    /// Records one dispatch of `threads` threads in its own compute pass (with timestamps at its
    /// start and end when `timestamps` gives the query set and the first of two indices).
    pub fn dispatch(
        &self,
        enc: &mut wgpu::CommandEncoder,
        threads: u32,
        max_dim: u32,
        timestamps: Option<(&wgpu::QuerySet, u32)>,
    ) {
        let timestamp_writes = timestamps.map(|(q, i)| wgpu::ComputePassTimestampWrites {
            query_set: q,
            beginning_of_pass_write_index: Some(i),
            end_of_pass_write_index: Some(i + 1),
        });
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(&self.name),
            timestamp_writes,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        let (x, y) = workgroups(threads, self.wg, max_dim);
        pass.dispatch_workgroups(x, y, 1);
    }
}

/// A storage buffer of `bytes` (at least 16) that can be copied to and from.
pub fn storage(ctx: &GpuContext, label: &str, bytes: u64) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16).next_multiple_of(16),
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// A uniform buffer holding `data`.
pub fn uniform(ctx: &GpuContext, label: &str, data: &[u8]) -> wgpu::Buffer {
    let b = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (data.len() as u64).max(16).next_multiple_of(16),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    ctx.queue.write_buffer(&b, 0, data);
    b
}

/// Copies `bytes` from the start of each `(buffer, bytes)` and returns their contents, in one
/// submission and one wait.
pub fn read_buffers(
    ctx: &GpuContext,
    parts: &[(&wgpu::Buffer, u64)],
) -> anyhow::Result<Vec<Vec<u8>>> {
    let total: u64 = parts.iter().map(|p| p.1.next_multiple_of(16)).sum();
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: total.max(16),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut enc = ctx
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("readback"),
        });
    let mut offset = 0;
    for &(b, bytes) in parts {
        let n = bytes.next_multiple_of(4);
        if n > 0 {
            enc.copy_buffer_to_buffer(b, 0, &staging, offset, n);
        }
        offset += bytes.next_multiple_of(16);
    }
    ctx.queue.submit([enc.finish()]);
    let data = map_read(ctx, &staging, total.max(16))?;
    let mut out = Vec::with_capacity(parts.len());
    let mut offset = 0usize;
    for &(_, bytes) in parts {
        out.push(data[offset..offset + bytes as usize].to_vec());
        offset += bytes.next_multiple_of(16) as usize;
    }
    Ok(out)
}

/// Maps the first `bytes` of a MAP_READ buffer after the work submitted so far, and returns them.
pub fn map_read(ctx: &GpuContext, staging: &wgpu::Buffer, bytes: u64) -> anyhow::Result<Vec<u8>> {
    let slice = staging.slice(0..bytes);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .context("waiting for the GPU")?;
    rx.recv()
        .context("the GPU readback was dropped")?
        .context("mapping a GPU readback buffer")?;
    let data = slice
        .get_mapped_range()
        .context("reading a GPU readback buffer")?
        .to_vec();
    staging.unmap();
    Ok(data)
}
