//! The closed-form IK items of an arm whose exact structure has a plan: its shape, its
//! product-of-exponentials data from the exact geometry, the plan as a constant (built at
//! compile time by `closed_form::Plan::exact`, the runtime's own code) and `ik`. An arm
//! without a plan gets `IK_SHAPE = None` and a line in its docs saying why.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::geometry::{Motion, Structure, frame::to_f64_3};
use dh_core::ik::{Class, PlanShape, Position};

/// The closed-form items of an arm of `n` joints and the line for its type's docs.
/// `limits`: a constant expression of the arm's `[Option<JointLimits>; n]` (the table's, or,
/// for a chain-only arm, its `CHAIN` joints' one by one: `ArmChain::limits` is not `const`).
pub(super) fn ik_items(
    n: usize,
    structure: &Structure,
    limits: &TokenStream,
) -> (String, TokenStream) {
    let cf = quote! { ::generated_kin::closed_form };
    let n_lit = Literal::usize_unsuffixed(n);
    let shape = structure
        .plan_shape()
        .and_then(|shape| match &structure.poe {
            Some(poe) if poe.axes.iter().all(|a| a.motion == Motion::Revolute) => Ok((shape, poe)),
            _ => Err("the arm has no exact product-of-exponentials form of revolute joints".into()),
        });
    let (shape, poe) = match shape {
        Ok(found) => found,
        Err(reason) => {
            let doc = format!(
                " Closed-form IK: none (no `ik`; the numeric IK serves it). Looked for a 6R \
                 with a spherical wrist or three parallel axes (7R: with one joint fixed), \
                 directly or reversed: {reason}"
            );
            let items = quote! {
                /// The closed-form IK's plan shape: `None`, this arm has no plan (see the
                /// type's docs).
                pub const IK_SHAPE: ::core::option::Option<#cf::PlanShape> = ::core::option::Option::None;
            };
            return (doc, items);
        }
    };
    let vec3 = |v: [f64; 3]| {
        let [x, y, z] = v.map(Literal::f64_unsuffixed);
        quote! { [#x, #y, #z] }
    };
    let axes = poe.axes.iter().map(|a| vec3(to_f64_3(&a.h)));
    let points = poe.axes.iter().map(|a| vec3(to_f64_3(&a.p)));
    let (rotation, translation) = poe.tool.to_f64();
    let rotation = rotation.map(vec3);
    let translation = vec3(translation);
    let shape_tokens = shape_tokens(&shape);
    let class = describe(&shape);
    let solve_doc = format!(
        " Every branch of `target` (`world_T_tool`) by the closed form: {class}. The plan is \
         the constant [`Self::IK_PLAN`], built at compile time from the exact geometry; the \
         solve is `closed_form::Plan::solve` run over that constant data: one compiled solver \
         per class and joint count, shared by the arms (its subproblems inlined into it, \
         each branch without a loop over a plan), not code emitted per arm. `seed` gives a free angle at a \
         singular pose and the representatives of joints whose limits span a turn or more. \
         See `closed_form::Plan::solve` for the results and errors."
    );
    let ik_fn = match shape.free_joint {
        None => quote! {
            #[doc = #solve_doc]
            #[inline]
            pub fn ik(
                target: &::generated_kin::Pose<f64>,
                seed: ::core::option::Option<&[f64; #n_lit]>,
            ) -> ::core::result::Result<#cf::IkSolutions<#n_lit>, #cf::SolveError> {
                Self::IK_PLAN.solve(target, ::core::option::Option::None, seed)
            }
        },
        Some(j) => {
            let name = structure.names.get(j).map_or("", String::as_str);
            let free_doc = format!(
                " `free` is the value (radians, taken modulo 2 pi into its limits) of joint {} \
                 (`{name}`), the redundancy parameter: fixing it leaves a 6R that the \
                 subproblems solve ({class}). The compiler's exact structure detection chose \
                 it (`dh_codegen::geometry::Structure::free_joint`; the other joints whose \
                 fixing leaves a class it knows: {}).",
                j + 1,
                candidates(structure, j)
            );
            quote! {
                #[doc = #solve_doc]
                #[doc = ""]
                #[doc = #free_doc]
                #[inline]
                pub fn ik(
                    target: &::generated_kin::Pose<f64>,
                    free: f64,
                    seed: ::core::option::Option<&[f64; #n_lit]>,
                ) -> ::core::result::Result<#cf::IkSolutions<#n_lit>, #cf::SolveError> {
                    Self::IK_PLAN.solve(target, ::core::option::Option::Some(free), seed)
                }
            }
        }
    };
    let items = quote! {
        /// The closed-form IK's plan shape (the class of the 6R solved, whether from the tool,
        /// the free joint of a 7R arm), from the exact structure detection.
        pub const IK_SHAPE: ::core::option::Option<#cf::PlanShape> =
            ::core::option::Option::Some(#shape_tokens);
        /// The arm in product-of-exponentials form: unit axes and points at `q = 0` and the
        /// tool pose, from the exact geometry rounded once to `f64`.
        pub const POE: #cf::PoeArm<#n_lit> = #cf::PoeArm {
            axes: [#(#axes),*],
            points: [#(#points),*],
            tool: ::generated_kin::Pose {
                rotation: [#(#rotation),*],
                translation: #translation,
            },
            limits: #limits,
        };
        /// The closed-form plan of [`Self::ik`], evaluated at compile time
        /// (`closed_form::Plan::exact`: the class proved exactly, no checks at run time).
        pub const IK_PLAN: #cf::Plan<#n_lit> = #cf::Plan::exact(Self::POE, #shape_tokens);
        #ik_fn
    };
    let doc = match shape.free_joint {
        None => format!(" Closed-form IK: [`Self::ik`], every branch ({class})."),
        Some(j) => format!(
            " Closed-form IK: [`Self::ik`], every branch at a given value of joint {} ({class}).",
            j + 1
        ),
    };
    (doc, items)
}

/// The other joints whose fixing leaves a solvable 6R, 1-based, or "none".
fn candidates(structure: &Structure, chosen: usize) -> String {
    let others: Vec<String> = structure
        .free_candidates
        .iter()
        .filter(|(j, _)| *j != chosen)
        .map(|(j, _)| (j + 1).to_string())
        .collect();
    if others.is_empty() {
        "none".into()
    } else {
        others.join(", ")
    }
}

/// The class in words.
fn describe(shape: &PlanShape) -> String {
    let class = match shape.class {
        Class::SphericalWrist {
            position: Position::TwoIntersecting,
        } => "spherical wrist, axes 1 and 2 meeting: SP3, SP2; SP2, SP1",
        Class::SphericalWrist {
            position: Position::TwoParallel,
        } => "spherical wrist, axes 2 and 3 parallel: SP4, SP3, SP1; SP2, SP1",
        Class::ThreeParallel => "three parallel axes: SP4, SP4, SP1, SP1, SP3, SP1",
    };
    if shape.reversed {
        format!("{class}, of the chain reversed (from the tool)")
    } else {
        class.to_owned()
    }
}

/// `PlanShape { .. }` as tokens.
fn shape_tokens(shape: &PlanShape) -> TokenStream {
    let cf = quote! { ::generated_kin::closed_form };
    let class = match shape.class {
        Class::SphericalWrist { position } => {
            let position = match position {
                Position::TwoIntersecting => quote! { TwoIntersecting },
                Position::TwoParallel => quote! { TwoParallel },
            };
            quote! { #cf::Class::SphericalWrist { position: #cf::Position::#position } }
        }
        Class::ThreeParallel => quote! { #cf::Class::ThreeParallel },
    };
    let reversed = shape.reversed;
    let free = match shape.free_joint {
        Some(j) => {
            let j = Literal::usize_unsuffixed(j);
            quote! { ::core::option::Option::Some(#j) }
        }
        None => quote! { ::core::option::Option::None },
    };
    quote! { #cf::PlanShape { class: #class, reversed: #reversed, free_joint: #free } }
}
