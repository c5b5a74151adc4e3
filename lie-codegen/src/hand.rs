//! The planner-side items of a stratified or hand module: the layout of the stratified system
//! as data, and for a hand its geometry (surface `c, c_u, c_v`; every chain's points and
//! fingertip Jacobian) as generated code, its numeric description and its `planner()`.

use crate::emit::{function_body, OpCount};
use lie_core::expr::Id;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use strata_spec::chain::JointKind;
use strata_spec::collision::{Geometry, Shape};
use strata_spec::Layout;
use strata_spec::{ContactModel, Finger, Hand, HandSpec, Kinematics, Task};

fn f(x: f64) -> TokenStream {
    let l = Literal::f64_suffixed(x.abs());
    if x < 0.0 {
        quote!(-#l)
    } else {
        quote!(#l)
    }
}

fn u(k: usize) -> Literal {
    Literal::usize_unsuffixed(k)
}

fn strings(v: &[String]) -> TokenStream {
    quote!(vec![#(#v.to_string()),*])
}

fn usizes(v: &[usize]) -> TokenStream {
    let v = v.iter().map(|&k| u(k));
    quote!(vec![#(#v),*])
}

fn f3(v: [f64; 3]) -> TokenStream {
    let [a, b, c] = v.map(f);
    quote!([#a, #b, #c])
}

/// `pub fn layout() -> Layout`: the stratified system's shape as data.
pub(crate) fn layout_fn(l: &Layout) -> TokenStream {
    let constraints = strings(&l.constraints);
    let strata = l.strata.iter().map(|s| {
        let (c, fl, li, o) = (
            usizes(&s.contacts),
            strings(&s.fields),
            usizes(&s.lifts),
            u(s.offset),
        );
        quote!(::planner::stratified::StratumLayout { contacts: #c, fields: #fl, lifts: #li, offset: #o })
    });
    let gens = l.generators.iter().map(|(k, i, t)| {
        let (k, i) = (u(*k), u(*i));
        let t = format_ident!("{}", format!("{t:?}"));
        quote!((#k, #i, ::lie_core::stratified::Transfer::#t))
    });
    let tang = l.tangency.iter().map(|(i, j)| {
        let (i, j) = (u(*i), u(*j));
        quote!((#i, #j))
    });
    let bottom = u(l.bottom);
    quote! {
        /// The layout of the stratified system: fields per stratum, lifts, how each generator
        /// was brought to the bottom stratum, and where tangency is checked (seed eq. 14).
        pub fn layout() -> ::planner::stratified::Layout {
            ::planner::stratified::Layout {
                constraints: #constraints,
                strata: vec![#(#strata),*],
                bottom: #bottom,
                generators: vec![#(#gens),*],
                tangency: vec![#(#tang),*],
            }
        }
    }
}

fn kinematics(k: &Kinematics) -> TokenStream {
    let (n, j, l) = (&k.name, strings(&k.joints), u(k.links));
    let limits = match &k.limits {
        Some(v) => {
            let v = v.iter().map(|[a, b]| {
                let (a, b) = (f(*a), f(*b));
                quote!([#a, #b])
            });
            quote!(Some(vec![#(#v),*]))
        }
        None => quote!(None),
    };
    let chain = match &k.chain {
        Some((joints, tip)) => {
            let js = joints.iter().map(|j| {
                let kind = match j.kind {
                    JointKind::Revolute => quote!(Revolute),
                    JointKind::Prismatic => quote!(Prismatic),
                    JointKind::Fixed => quote!(Fixed),
                };
                let o = j.origin.iter();
                let (rpy, axis) = (f3(j.rpy), f3(j.axis));
                let mimic = match j.mimic {
                    None => quote!(None),
                    Some(m) => {
                        let (l, k, o) = (m.leader, m.multiplier, m.offset);
                        quote!(Some(::planner::hand::chain::Mimic { leader: #l, multiplier: #k, offset: #o }))
                    }
                };
                quote!(::planner::hand::chain::Joint {
                    kind: ::planner::hand::chain::JointKind::#kind,
                    origin: [#(#o.to_string()),*],
                    rpy: #rpy,
                    axis: #axis,
                    mimic: #mimic,
                })
            });
            let t = f3(*tip);
            quote!(Some((vec![#(#js),*], #t)))
        }
        None => quote!(None),
    };
    let shapes = k.shapes.iter().map(|s| {
        let (j, link, shape) = (u(s.joint), &s.link, shape(&s.shape));
        quote!(::planner::hand::collision::LinkShape { joint: #j, link: #link.to_string(), shape: #shape })
    });
    let inertials = k.inertials.iter().map(|i| {
        let (j, link, m) = (u(i.joint), &i.link, f(i.inertial.mass));
        let (xyz, rpy) = (f3(i.inertial.xyz), f3(i.inertial.rpy));
        let t = i.inertial.inertia.map(f);
        quote!(::planner::hand::inertial::LinkInertial { joint: #j, link: #link.to_string(), inertial: ::planner::hand::inertial::Inertial { mass: #m, xyz: #xyz, rpy: #rpy, inertia: [#(#t),*] } })
    });
    quote!(::planner::hand::Kinematics { name: #n.to_string(), joints: #j, links: #l, limits: #limits, chain: #chain, shapes: vec![#(#shapes),*], inertials: vec![#(#inertials),*] })
}

/// A collision shape's literal.
fn shape(s: &Shape) -> TokenStream {
    let rows = s.rotation.map(f3);
    let xyz = f3(s.xyz);
    let g = match &s.geometry {
        Geometry::Box { size } => {
            let size = f3(*size);
            quote!(Box { size: #size })
        }
        Geometry::Cylinder { radius, length } => {
            let (r, l) = (f(*radius), f(*length));
            quote!(Cylinder { radius: #r, length: #l })
        }
        Geometry::Sphere { radius } => {
            let r = f(*radius);
            quote!(Sphere { radius: #r })
        }
        Geometry::Capsule { radius, length } => {
            let (r, l) = (f(*radius), f(*length));
            quote!(Capsule { radius: #r, length: #l })
        }
        Geometry::Hull { points } => {
            let p = points.iter().map(|p| f3(*p));
            quote!(Hull {
                points: vec![#(#p),*]
            })
        }
    };
    quote!(::planner::hand::collision::Shape { rotation: [#(#rows),*], xyz: #xyz, geometry: ::planner::hand::collision::Geometry::#g })
}

fn finger(x: &Finger) -> TokenStream {
    let (n, k, b, y, r) = (&x.name, u(x.kinematics), f3(x.base), f3(x.rpy), f3(x.ray));
    let g = match &x.guess {
        Some(g) => {
            let g = g.iter().map(|v| f(*v));
            quote!(Some(vec![#(#g),*]))
        }
        None => quote!(None),
    };
    let radius = f(x.radius);
    let fit = option(x.tip_fit.as_ref(), |t| {
        let (c, r, d) = (f3(t.centre), f(t.radius), f(t.deviation));
        quote!(::planner::hand::TipFit { centre: #c, radius: #r, deviation: #d })
    });
    quote!(::planner::hand::Finger { name: #n.to_string(), kinematics: #k, base: #b, rpy: #y, ray: #r, guess: #g, radius: #radius, tip_fit: #fit })
}

fn task(t: &Task) -> TokenStream {
    let (a, g, s) = (f3(t.axis), f(t.angle), u(t.subsegments));
    quote!(::planner::hand::Task { axis: #a, angle: #g, subsegments: #s })
}

/// `Some(literal)` of a value, or `None`.
fn option<T>(v: Option<&T>, literal: impl Fn(&T) -> TokenStream) -> TokenStream {
    match v {
        None => quote!(None),
        Some(x) => {
            let x = literal(x);
            quote!(Some(#x))
        }
    }
}

fn hand_fn(h: &Hand) -> TokenStream {
    let name = &h.name;
    let params = h.params.iter().map(|(n, v)| {
        let v = f(*v);
        quote!((#n.to_string(), #v))
    });
    let [u0, u1] = h.u_range.map(f);
    let surface = h.surface.iter();
    let radius = f(h.radius);
    let load: Vec<TokenStream> = h.load.iter().map(|&v| f(v)).collect();
    let kin = h.kinematics.iter().map(kinematics);
    let fingers = h.fingers.iter().map(finger);
    let model = match h.model {
        ContactModel::Point => quote!(::planner::hand::ContactModel::Point),
        ContactModel::Soft { torsion } => {
            let t = f(torsion);
            quote!(::planner::hand::ContactModel::Soft { torsion: #t })
        }
    };
    let (mu, safety, lift) = (f(h.mu), f(h.safety), f(h.lift));
    let (squeeze, stiffness) = (f(h.squeeze), f(h.stiffness));
    let t = option(h.task.as_ref(), task);
    let servo = option(h.servo.as_ref(), |s| {
        let (kp, kd) = (f(s.kp), f(s.kd));
        let tl = option(s.torque_limit.as_ref(), |t| f(*t));
        let (arm, damp) = (f(s.dynamics.armature), f(s.dynamics.damping));
        let dynamics = quote!(::planner::hand::JointDynamics { armature: #arm, damping: #damp });
        quote!(::planner::hand::Servo { kp: #kp, kd: #kd, torque_limit: #tl, dynamics: #dynamics })
    });
    let weight = option(h.weight.as_ref(), |w| {
        let m = f(w.mass);
        let g = w.gravity.map(f);
        quote!(::planner::hand::Weight { mass: #m, gravity: [#(#g),*] })
    });
    let palm = h.palm.iter().map(shape);
    let max_curvature = option(h.max_curvature.as_ref(), |k| f(*k));
    let (vs, va, dw, hz) = (
        f(h.motion.joint_speed),
        f(h.motion.joint_acceleration),
        f(h.motion.dwell),
        f(h.motion.rate),
    );
    quote! {
        /// The hand: names, parameters, fingers, contact model, friction and task.
        #[allow(clippy::all)]
        pub fn hand() -> ::planner::hand::Hand {
            ::planner::hand::Hand {
                name: #name.to_string(),
                params: vec![#(#params),*],
                surface: [#(#surface.to_string()),*],
                u_range: [#u0, #u1],
                load: [#(#load),*],
                kinematics: vec![#(#kin),*],
                fingers: vec![#(#fingers),*],
                model: #model,
                mu: #mu,
                safety: #safety,
                squeeze: #squeeze,
                stiffness: #stiffness,
                radius: #radius,
                lift: #lift,
                task: #t,
                motion: ::planner::hand::Motion { joint_speed: #vs, joint_acceleration: #va, dwell: #dw, rate: #hz },
                servo: #servo,
                weight: #weight,
                palm: vec![#(#palm),*],
                max_curvature: #max_curvature,
            }
        }
    }
}

/// A `match k { … }` over chains, one arm per chain with its own CSE pass.
fn chain_match(arms: Vec<(TokenStream, OpCount)>, ops: &mut OpCount) -> TokenStream {
    let arms = arms.into_iter().enumerate().map(|(k, (body, c))| {
        ops.add += c.add;
        ops.mul += c.mul;
        ops.div += c.div;
        ops.call += c.call;
        let k = u(k);
        quote!(#k => { #body })
    });
    quote! {
        match k {
            #(#arms)*
            _ => panic!("chain index {k} out of range"),
        }
    }
}

/// The geometry struct, `hand()`, `task()` and `planner()` of a hand module.
pub(crate) fn hand_items(
    spec: &HandSpec,
    strata: &Ident,
    ext: &Ident,
    states: &[String],
) -> (TokenStream, Vec<(&'static str, OpCount)>) {
    let h = &spec.hand;
    let geo = format_ident!("{}Geometry", crate::type_name(&h.name));
    let surface: Vec<Id> = spec.surface.iter().flatten().copied().collect();
    let (sbody, sops) = function_body(&spec.surface_pool, &surface);
    // the point alone, for the distance searches (the same nodes, so the same bits)
    let (cbody, cops) = function_body(&spec.surface_pool, &spec.surface[0]);
    let (mut pops, mut jops) = (OpCount::default(), OpCount::default());
    let mut points = Vec::new();
    let mut jacobians = Vec::new();
    for (c, k) in spec.chains.iter().zip(&h.kinematics) {
        let (pool, ids, jac) = c.points_and_jacobian(k.joints.len());
        points.push(function_body(&pool, &ids));
        jacobians.push(function_body(&pool, &jac));
    }
    let points = chain_match(points, &mut pops);
    let jacobians = chain_match(jacobians, &mut jops);
    let hand = hand_fn(h);
    let task = match &h.task {
        Some(t) => task(t),
        None => quote!(::planner::hand::Task::default()),
    };
    let sdoc = format!(
        " The surface and chains of `{}`, as generated code.",
        h.name
    );
    let tokens = quote! {
        #[doc = #sdoc]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct #geo;

        impl ::planner::hand::HandGeometry for #geo {
            #[allow(unused_variables, clippy::all)]
            fn surface(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 9]) {
                let x = [u, v];
                #sbody
            }
            #[allow(unused_variables, clippy::all)]
            fn surface_point(&self, u: f64, v: f64, p: &[f64], out: &mut [f64; 3]) {
                let x = [u, v];
                #cbody
            }
            #[allow(unused_variables, clippy::all)]
            fn chain_points(&self, k: usize, x: &[f64], p: &[f64], out: &mut [f64]) {
                #points
            }
            #[allow(unused_variables, clippy::all)]
            fn tip_jacobian(&self, k: usize, x: &[f64], p: &[f64], out: &mut [f64]) {
                #jacobians
            }
        }

        #hand

        /// The spec's task (the seed's when the spec has none).
        #[allow(clippy::all)]
        pub fn task() -> ::planner::hand::Task {
            #task
        }

        /// The hand's planner: everything generated, nothing read or derived at run time.
        pub fn planner() -> ::planner::hand::HandPlanner {
            ::planner::hand::HandPlanner::generated(::planner::hand::GeneratedHand {
                hand: hand(),
                geometry: Box::new(#geo),
                strata: Box::new(#strata),
                extended: Box::new(#ext),
                layout: layout(),
                states: vec![#(#states.to_string()),*],
                degree: DEGREE,
                fingerprint: FINGERPRINT,
            })
        }
    };
    (
        tokens,
        vec![
            ("surface", sops),
            ("surface_point", cops),
            ("chain_points", pops),
            ("tip_jacobian", jops),
        ],
    )
}
