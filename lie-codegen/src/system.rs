//! The module for one system: a unit struct implementing [`lie_core::eval::SystemEval`] —
//! fields, each field alone, constant fields, Hall brackets to the degree (the extended
//! system), their Jacobians, constraints and their gradients.

use crate::dispatch;
use crate::emit::{self, OpCount};
use crate::{type_name, CodegenError, Generated};
use lie_core::eval::SystemOutputs;
use lie_core::system::System;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// Generate the module for `sys` with Hall brackets up to `degree`; `label` names the spec in
/// the banner.
pub fn generate(sys: &System, degree: usize, label: &str) -> Result<Generated, CodegenError> {
    let (tokens, ops) = system_items(sys, degree)?;
    let source = render(label, &format!("degree {degree}"), tokens, &ops)?;
    Ok(Generated {
        source,
        type_name: type_name(sys.name()),
        ops,
    })
}

/// Op counts per emitted function.
pub(crate) type Ops = Vec<(&'static str, OpCount)>;

/// The items of [`generate`] (the struct, its constants and its `SystemEval`), and op counts.
pub(crate) fn system_items(
    sys: &System,
    degree: usize,
) -> Result<(TokenStream, Ops), CodegenError> {
    let mut sys = sys.clone();
    let outputs = SystemOutputs::new(&mut sys, degree).map_err(CodegenError::Lie)?;
    let n = sys.states().len();
    let np = sys.params().len();
    let m = outputs.fields.len() / n;
    let s = outputs.extended.len() / n;
    let c = outputs.constraints.len();
    let pool = sys.pool();
    let ty = format_ident!("{}", type_name(sys.name()));
    let (mut methods, mut kernels, ops) = eval_methods(pool, &outputs);
    let field = field_method(pool, &outputs, n, m);
    methods.extend(field.method);
    kernels.extend(field.kernels);
    let name = sys.name().to_string();
    let (nl, npl, ml, sl, cl) = [n, np, m, s, c].map(Literal::usize_unsuffixed).into();
    let defaults = param_defaults(&sys);
    let brackets = bracket_names(&sys, &outputs);
    let constant = &outputs.constant_fields;
    let state_names: Vec<&str> = sys.states().iter().map(String::as_str).collect();
    let param_names: Vec<&str> = sys.params().iter().map(|(p, _)| p.as_str()).collect();
    let defaults_doc = if param_names.is_empty() {
        " Default parameter values (none).".to_string()
    } else {
        format!(
            " Default parameter values, in the order `p` is indexed: {}.",
            param_names
                .iter()
                .map(|p| format!("`{p}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let param_names_doc = " Parameter names, in the order `p` is indexed.";
    let struct_doc = format!(" The `{name}` system ({n} states, {m} fields, brackets to degree {degree}: {s} extended fields).");
    let tokens = quote! {
        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct #ty;

        impl #ty {
            /// Number of states.
            pub const DIM: usize = #nl;
            /// Number of parameters.
            pub const PARAMS: usize = #npl;
            #[doc = #defaults_doc]
            pub const PARAM_DEFAULTS: [f64; #npl] = [#(#defaults),*];
            #[doc = #param_names_doc]
            pub const PARAM_NAMES: [&str; #npl] = [#(#param_names),*];
            /// State names.
            pub const STATE_NAMES: [&str; #nl] = [#(#state_names),*];
            /// The extended fields, in Hall-basis order.
            pub const BRACKETS: [&str; #sl] = [#(#brackets),*];
            /// Which fields are constant (their flow is `x + t g`).
            pub const CONSTANT_FIELDS: [bool; #ml] = [#(#constant),*];
            #kernels
        }

        impl ::lie_core::eval::SystemEval for #ty {
            fn name(&self) -> &str { #name }
            fn dim(&self) -> usize { #nl }
            fn params(&self) -> usize { #npl }
            fn inputs(&self) -> usize { #ml }
            fn extended_len(&self) -> usize { #sl }
            fn constraints_len(&self) -> usize { #cl }
            #methods
            fn field_is_constant(&self, j: usize) -> bool {
                Self::CONSTANT_FIELDS.get(j).copied().unwrap_or(false)
            }
        }
    };
    Ok((tokens, ops))
}

/// The five evaluation methods of `SystemEval` (fields, extended fields, their Jacobians,
/// constraints and their gradients), each with its op count, as dispatching methods and
/// their kernels ([`dispatch`]).
fn eval_methods(
    pool: &lie_core::expr::Pool,
    outputs: &SystemOutputs,
) -> (TokenStream, TokenStream, Ops) {
    let functions: [(&'static str, &[lie_core::expr::Id], &str); 5] = [
        (
            "fields",
            &outputs.fields,
            "The fields as an n × m column-major matrix.",
        ),
        (
            "extended",
            &outputs.extended,
            "The extended system [b_1(x) … b_s(x)] (Hall brackets), n × s column-major.",
        ),
        (
            "extended_jacobians",
            &outputs.jacobians,
            "Jacobians ∂b_j/∂x, s column-major n × n blocks.",
        ),
        (
            "constraints",
            &outputs.constraints,
            "Constraint values Φ_i(x).",
        ),
        (
            "constraint_gradients",
            &outputs.gradients,
            "Constraint gradients dΦ_i, n × c column-major.",
        ),
    ];
    let mut ops = Vec::new();
    let (mut methods, mut kernels) = (TokenStream::new(), TokenStream::new());
    for (name, ids, doc) in functions {
        let (body, count) = emit::function_body(pool, ids);
        let len = Literal::usize_unsuffixed(ids.len());
        let out_check = if ids.is_empty() {
            quote!()
        } else {
            quote!(&& out.len() >= #len)
        };
        let d = dispatch::dispatched(
            name,
            quote!(x: &[f64], p: &[f64], out: &mut [f64]),
            quote!(x, p, out),
            &[format!(" {doc}"), format!(" After CSE: {count}.")],
            quote! {
                assert!(x.len() >= Self::DIM && p.len() >= Self::PARAMS #out_check, "wrong slice lengths for this system");
                #body
            },
        );
        methods.extend(d.method);
        kernels.extend(d.kernels);
        ops.push((name, count));
    }
    let batch = batch_method(pool, &outputs.extended);
    methods.extend(batch.method);
    kernels.extend(batch.kernels);
    (methods, kernels, ops)
}

/// `extended_batch`: four states per step through the lanes body ([`emit::lanes_body`]), the
/// states left over one at a time through `extended_kernel`.
fn batch_method(pool: &lie_core::expr::Pool, ids: &[lie_core::expr::Id]) -> dispatch::Dispatched {
    let (body, count) = emit::lanes_body(pool, ids, LANES);
    let (k, len) = (
        Literal::usize_unsuffixed(LANES),
        Literal::usize_unsuffixed(ids.len()),
    );
    dispatch::dispatched(
        "extended_batch",
        quote!(xs: &[f64], p: &[f64], out: &mut [f64]),
        quote!(xs, p, out),
        &[
            " The extended system at `xs.len() / n` states, four at a time in vector lanes (the same bits as `extended`).".to_string(),
            format!(" After CSE, per state: {count}."),
        ],
        quote! {
            assert!(xs.len() % Self::DIM == 0 && out.len() >= xs.len() / Self::DIM * #len && p.len() >= Self::PARAMS, "wrong slice lengths for this system");
            let states = xs.len() / Self::DIM;
            let full = states - states % #k;
            for b in (0..full).step_by(#k) {
                let x: [[f64; Self::DIM]; #k] = ::core::array::from_fn(|l| {
                    ::core::array::from_fn(|i| xs[(b + l) * Self::DIM + i])
                });
                let mut lanes = [[0.0f64; #len]; #k];
                {
                    let out = &mut lanes;
                    #body
                }
                for (l, o) in lanes.iter().enumerate() {
                    out[(b + l) * #len..(b + l + 1) * #len].copy_from_slice(o);
                }
            }
            for i in full..states {
                Self::extended_kernel(&xs[i * Self::DIM..(i + 1) * Self::DIM], p, &mut out[i * #len..(i + 1) * #len]);
            }
        },
    )
}

/// States per step of a batch evaluation: four `f64` lanes fill an AVX2 register.
const LANES: usize = 4;

/// `field(j, ..)`: one field alone, for simulating a flow along it (its own CSE pass per
/// field).
fn field_method(
    pool: &lie_core::expr::Pool,
    outputs: &SystemOutputs,
    n: usize,
    m: usize,
) -> dispatch::Dispatched {
    let mut arms = TokenStream::new();
    let mut field_ops = Vec::with_capacity(m);
    for j in 0..m {
        let (body, count) = emit::function_body(pool, &outputs.fields[j * n..(j + 1) * n]);
        let jl = Literal::usize_unsuffixed(j);
        arms.extend(quote!(#jl => { #body }));
        field_ops.push(count.total());
    }
    let field_doc = format!(
        " Field `j` alone (n entries). After CSE, per field: {} ops.",
        field_ops
            .iter()
            .map(|c| c.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let nlen = Literal::usize_unsuffixed(n);
    let mlen = Literal::usize_unsuffixed(m);
    dispatch::dispatched(
        "field",
        quote!(j: usize, x: &[f64], p: &[f64], out: &mut [f64]),
        quote!(j, x, p, out),
        &[field_doc],
        quote! {
            assert!(x.len() >= Self::DIM && p.len() >= Self::PARAMS && out.len() >= #nlen && j < #mlen, "wrong slice lengths or field index for this system");
            match j {
                #arms
                _ => unreachable!("field index checked above"),
            }
        },
    )
}

/// The parameters' default values as `f64` literals.
fn param_defaults(sys: &System) -> Vec<TokenStream> {
    sys.params()
        .iter()
        .map(|(_, v)| {
            let l = Literal::f64_suffixed(v.abs());
            if *v < 0.0 {
                quote!(-#l)
            } else {
                quote!(#l)
            }
        })
        .collect()
}

/// The extended fields' brackets, written with the fields' names.
fn bracket_names(sys: &System, outputs: &SystemOutputs) -> Vec<String> {
    outputs
        .basis
        .iter()
        .map(|e| {
            let mut t = outputs.basis.tree(e).to_string();
            let names: Vec<&str> = if sys.is_stratified() {
                sys.strata()
                    .iter()
                    .flat_map(|s| s.fields.iter().map(|f| f.name.as_str()))
                    .collect()
            } else {
                sys.fields().iter().map(|f| f.name.as_str()).collect()
            };
            for (i, nm) in names.iter().enumerate().rev() {
                t = t.replace(&format!("g{}", i + 1), nm);
            }
            t
        })
        .collect()
}

/// Format `tokens` as a module: the banner (`what` says the degree and kind), op counts per
/// function, then the code, validated by `syn` and formatted by `prettyplease`.
pub(crate) fn render(
    label: &str,
    what: &str,
    tokens: TokenStream,
    ops: &[(&'static str, OpCount)],
) -> Result<String, CodegenError> {
    let file: syn::File = syn::parse2(tokens).map_err(|e| CodegenError::Invalid(e.to_string()))?;
    let mut source = format!(
        "// @generated by lie-codegen {} from {label} ({what}). Do not edit.\n",
        env!("CARGO_PKG_VERSION")
    );
    for (f, count) in ops {
        source.push_str(&format!("// {f}: {count}\n"));
    }
    source.push_str(&prettyplease::unparse(&file));
    Ok(source)
}
