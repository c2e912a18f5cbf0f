//! Expressions to registers.

use chiaro_bytecode as bc;

use super::{bc_type, Frame, Lower};
use crate::ast::*;
use crate::builtins::{flags, Builtin, BUILTINS};
use crate::check::{Callee, Var};
use crate::types::Ty;

/// How deep inlined calls may nest: RSL has no recursion, so deeper means a function calls
/// itself.
const MAX_INLINE_DEPTH: usize = 64;

fn binary(op: BinOp) -> bc::BinaryOp {
    match op {
        BinOp::Or => bc::BinaryOp::Or,
        BinOp::And => bc::BinaryOp::And,
        BinOp::Eq => bc::BinaryOp::Eq,
        BinOp::Ne => bc::BinaryOp::Ne,
        BinOp::Lt => bc::BinaryOp::Lt,
        BinOp::Le => bc::BinaryOp::Le,
        BinOp::Gt => bc::BinaryOp::Gt,
        BinOp::Ge => bc::BinaryOp::Ge,
        BinOp::Add => bc::BinaryOp::Add,
        BinOp::Sub => bc::BinaryOp::Sub,
        BinOp::Cross => bc::BinaryOp::Cross,
        BinOp::Mul => bc::BinaryOp::Mul,
        BinOp::Div => bc::BinaryOp::Div,
        BinOp::Dot => bc::BinaryOp::Dot,
    }
}

fn assign_op(op: AssignOp) -> Option<bc::BinaryOp> {
    match op {
        AssignOp::Set => None,
        AssignOp::Add => Some(bc::BinaryOp::Add),
        AssignOp::Sub => Some(bc::BinaryOp::Sub),
        AssignOp::Mul => Some(bc::BinaryOp::Mul),
        AssignOp::Div => Some(bc::BinaryOp::Div),
    }
}

/// The import signature of a built-in: `ret(args)` in the table's codes.
fn signature(b: &Builtin) -> String {
    format!("{}({})", b.ret, b.args)
}

impl Lower<'_, '_> {
    /// An expression's checked type (the checker ran without error, so it is known).
    pub(super) fn ty(&self, e: &Expr) -> Ty {
        self.facts
            .types
            .get(e.id.0 as usize)
            .copied()
            .flatten()
            .unwrap_or(Ty::Float)
    }

    pub(super) fn varying(&self, r: bc::Reg) -> bool {
        self.program.register(r).is_some_and(|x| x.varying)
    }

    /// A temporary; under a varying mask it varies whatever its operands, since lanes
    /// outside the mask keep their old values.
    pub(super) fn temp(&mut self, ty: Ty, varying: bool) -> bc::Reg {
        let varying = varying || self.varying_depth > 0;
        self.register(ty, varying, None)
    }

    /// `temp`, of a bytecode type.
    fn temp_of(&mut self, ty: bc::Type, varying: bool) -> bc::Reg {
        let varying = varying || self.varying_depth > 0;
        self.program.registers.push(bc::Register {
            ty,
            varying,
            name: None,
        });
        bc::Reg(self.program.registers.len() as u32 - 1)
    }

    pub(super) fn float(&mut self, v: f32) -> bc::Reg {
        if let Some(r) = self.floats.get(&v.to_bits()) {
            return *r;
        }
        let r = self.register(Ty::Float, false, None);
        self.program.constants.push((r, bc::Value::Float(v)));
        self.floats.insert(v.to_bits(), r);
        r
    }

    fn string(&mut self, s: &str) -> bc::Reg {
        if let Some(r) = self.strings.get(s) {
            return *r;
        }
        let r = self.register(Ty::String, false, None);
        self.program
            .constants
            .push((r, bc::Value::String(s.to_owned())));
        self.strings.insert(s.to_owned(), r);
        r
    }

    pub(super) fn import(&mut self, b: &Builtin) -> u32 {
        let key = (b.name.to_owned(), signature(b));
        if let Some(i) = self.imports.get(&key) {
            return *i;
        }
        // `environment("raytrace", R)` traces from `P`, which the shader need not name: the
        // renderer reads it from the run, so it is given one.
        if b.name == "environment" {
            let _ = self.var(&Var::Global("P".into()));
        }
        // `texture("map")` reads the map at the shader's `s` and `t`, so it is given them.
        if b.name == "texture" && b.args == "s." {
            for name in ["s", "t"] {
                let _ = self.var(&Var::Global(name.into()));
            }
        }
        let i = self.program.imports.len() as u32;
        self.program.imports.push(bc::Import {
            name: key.0.clone(),
            signature: key.1.clone(),
        });
        self.imports.insert(key, i);
        i
    }

    /// `dst = value`, converting as the checker allowed.
    pub(super) fn assign_into(&mut self, dst: bc::Reg, dst_ty: Ty, value: &Expr) {
        if let ExprKind::Array(items) = &value.kind {
            let elem = match dst_ty {
                Ty::Array { elem, .. } => Ty::of(elem),
                other => other,
            };
            for (i, item) in items.iter().enumerate() {
                if let Some(v) = self.expr(item, Some(elem)) {
                    let index = self.float(i as f32);
                    self.emit(bc::Inst::Store {
                        array: dst,
                        index,
                        src: v,
                    });
                }
            }
            return;
        }
        let uniform = !self.varying(dst);
        let outer = std::mem::replace(&mut self.uniform_target, uniform);
        let v = self.expr(value, Some(dst_ty));
        self.uniform_target = outer;
        if let Some(v) = v.filter(|v| *v != dst) {
            self.emit(bc::Inst::Move { dst, src: v });
        }
    }

    /// The register holding `e`'s value (`None` for void calls and errors). `want` is the
    /// type the context asks for, which makes a tuple a colour or a point.
    pub(super) fn expr(&mut self, e: &Expr, want: Option<Ty>) -> Option<bc::Reg> {
        let ty = self.ty(e);
        match &e.kind {
            ExprKind::Number(v) => Some(self.float(*v as f32)),
            ExprKind::Str(s) => Some(self.string(s)),
            ExprKind::Name(_) => {
                let var = self.facts.vars.get(&e.id)?.clone();
                self.var(&var)
            }
            ExprKind::Tuple(items) => {
                let parts: Option<Vec<bc::Reg>> = items
                    .iter()
                    .map(|i| self.expr(i, Some(Ty::Float)))
                    .collect();
                let parts = parts?;
                let varying = parts.iter().any(|p| self.varying(*p));
                let ty = match (ty, want) {
                    (Ty::Triple, Some(w)) if w.is_triple() => w,
                    (t, _) => t,
                };
                let dst = self.temp(ty, varying);
                self.emit(bc::Inst::Compose { dst, parts });
                Some(dst)
            }
            ExprKind::Array(_) => {
                self.unsupported(e.span, "an array initialiser outside a declaration");
                None
            }
            ExprKind::Unary(op, a) => {
                let a = self.expr(a, want)?;
                let varying = self.varying(a);
                let (op, ty) = match op {
                    UnaryOp::Neg => (bc::UnaryOp::Neg, ty),
                    UnaryOp::Not => (bc::UnaryOp::Not, Ty::Float),
                };
                let dst = self.temp(ty, varying);
                self.emit(bc::Inst::Unary { op, dst, a });
                Some(dst)
            }
            ExprKind::Binary(op, a, b) => {
                let arithmetic = matches!(op, BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div);
                let hint = if arithmetic { want } else { None };
                let (mut a, mut b) = (self.expr(a, hint)?, self.expr(b, hint)?);
                if matches!(op, BinOp::Eq | BinOp::Ne) {
                    (a, b) = self.comparable(a, b);
                }
                let varying = self.varying(a) || self.varying(b);
                let dst = self.temp(if ty == Ty::Bool { Ty::Float } else { ty }, varying);
                self.emit(bc::Inst::Binary {
                    op: binary(*op),
                    dst,
                    a,
                    b,
                });
                Some(dst)
            }
            ExprKind::Assign(op, target, value) => self.assignment(*op, target, value),
            ExprKind::Cond(c, a, b) => {
                let c = self.expr(c, None)?;
                // Its detail is known once both sides are lowered; it is fixed below.
                let dst = self.temp(ty, true);
                let if_at = self.emit(bc::Inst::If {
                    cond: c,
                    else_at: 0,
                });
                let ra = self.expr(a, Some(ty))?;
                self.emit(bc::Inst::Move { dst, src: ra });
                let else_at = self.emit(bc::Inst::Else { end_at: 0 });
                let rb = self.expr(b, Some(ty))?;
                self.emit(bc::Inst::Move { dst, src: rb });
                let end_at = self.emit(bc::Inst::EndIf);
                self.code()[if_at as usize] = bc::Inst::If { cond: c, else_at };
                self.code()[else_at as usize] = bc::Inst::Else { end_at };
                let varying = self.varying(c) || self.varying(ra) || self.varying(rb);
                if let Some(r) = self.program.registers.get_mut(dst.0 as usize) {
                    r.varying = varying;
                }
                Some(dst)
            }
            ExprKind::Call(f, args) => match self.facts.calls.get(&e.id).copied() {
                Some(Callee::Builtin(b)) => self.builtin(b, args),
                Some(Callee::User(id)) => self.inline(id, args, e),
                None => {
                    self.unsupported(f.span, "a call the checker did not resolve");
                    None
                }
            },
            ExprKind::Index(base, index) => {
                let (array, index) = (self.expr(base, None)?, self.expr(index, Some(Ty::Float))?);
                let varying = self.varying(array) || self.varying(index);
                let dst = self.temp(ty, varying);
                if self.ty(base) == Ty::String {
                    self.emit(bc::Inst::Channel {
                        dst,
                        name: array,
                        index,
                    });
                } else {
                    self.emit(bc::Inst::Load { dst, array, index });
                }
                Some(dst)
            }
            ExprKind::Cast {
                ty: to,
                space,
                expr,
            } => self.cast(Ty::of(*to), space.as_deref(), expr, e),
        }
    }

    /// The operands of `==` or `!=` made one type, as the checker compares them: a float
    /// beside a triple or matrix is widened (`P == 0`), and a colour beside a point is taken
    /// component by component.
    fn comparable(&mut self, a: bc::Reg, b: bc::Reg) -> (bc::Reg, bc::Reg) {
        let ty = |l: &Self, r: bc::Reg| l.program.register(r).map(|x| x.ty.base);
        let (Some(ta), Some(tb)) = (ty(self, a), ty(self, b)) else {
            return (a, b);
        };
        let same = ta == tb || (ta.is_geometric() && tb.is_geometric());
        if same {
            return (a, b);
        }
        let widen = |l: &mut Self, r: bc::Reg, to: bc::Base| {
            let t = l.temp_of(bc::Type::scalar(to), l.varying(r));
            l.emit(bc::Inst::Move { dst: t, src: r });
            t
        };
        if ta == bc::Base::Float {
            (widen(self, a, tb), b)
        } else {
            (a, widen(self, b, ta))
        }
    }

    fn assignment(&mut self, op: AssignOp, target: &Expr, value: &Expr) -> Option<bc::Reg> {
        let target_ty = self.ty(target);
        let (var_expr, index) = match &target.kind {
            ExprKind::Index(base, index) => (&**base, Some(&**index)),
            _ => (target, None),
        };
        let var = self.facts.vars.get(&var_expr.id)?.clone();
        self.written(&var);
        let reg = self.var(&var)?;
        let elem_ty = target_ty;
        let uniform = !self.varying(reg);
        let outer = std::mem::replace(&mut self.uniform_target, uniform);
        let value_reg = self.expr(value, Some(elem_ty));
        self.uniform_target = outer;
        let value_reg = value_reg?;
        match index {
            None => {
                match assign_op(op) {
                    None => {
                        if value_reg != reg {
                            self.emit(bc::Inst::Move {
                                dst: reg,
                                src: value_reg,
                            });
                        }
                    }
                    Some(bop) => {
                        self.emit(bc::Inst::Binary {
                            op: bop,
                            dst: reg,
                            a: reg,
                            b: value_reg,
                        });
                    }
                }
                Some(reg)
            }
            Some(index) => {
                let index = self.expr(index, Some(Ty::Float))?;
                let src = match assign_op(op) {
                    None => value_reg,
                    Some(bop) => {
                        let varying =
                            self.varying(reg) || self.varying(index) || self.varying(value_reg);
                        let old = self.temp(elem_ty, varying);
                        self.emit(bc::Inst::Load {
                            dst: old,
                            array: reg,
                            index,
                        });
                        self.emit(bc::Inst::Binary {
                            op: bop,
                            dst: old,
                            a: old,
                            b: value_reg,
                        });
                        old
                    }
                };
                self.emit(bc::Inst::Store {
                    array: reg,
                    index,
                    src,
                });
                Some(src)
            }
        }
    }

    /// Notes that a global is written, for the program's table of globals.
    pub(super) fn written(&mut self, var: &Var) {
        if let Var::Global(name) = var {
            let _ = self.var(var);
            if let Some(g) = self.program.globals.iter_mut().find(|g| g.name == **name) {
                g.written = true;
            }
        }
    }

    pub(super) fn builtin(&mut self, b: &'static Builtin, args: &[Expr]) -> Option<bc::Reg> {
        // `rayinfo("origin" | "direction" | "length")` reads the ray from `P` and `I`, which
        // the shader is then given where it does not name them.
        if b.name == "rayinfo" {
            for global in ["P", "I"] {
                self.var(&Var::Global(global.into()));
            }
        }
        let mut regs = Vec::with_capacity(args.len());
        let (formals, _) = crate::builtins::formals(b.args);
        for (i, a) in args.iter().enumerate() {
            // A repeated parameter stands for every argument from its place on.
            let formal = formals
                .get(i)
                .or_else(|| formals.last().filter(|f| f.repeat))
                .copied();
            let option_written = i > 0
                && matches!(&args[i - 1].kind, ExprKind::Str(name)
                    if crate::builtins::writes_option(b.name, name));
            if formal.is_some_and(|f| f.output) || option_written {
                if let Some(var) = self.facts.vars.get(&a.id).cloned() {
                    self.written(&var);
                }
            }
            let mut r = self.expr(a, formal.map(|f| f.ty))?;
            // A float where a triple or matrix is wanted (`clamp(Ci, 0, 1)`) is converted
            // here, as the checker allowed: the built-in reads the formal's width.
            let is_float = self
                .program
                .register(r)
                .is_some_and(|x| x.ty == bc::Type::scalar(bc::Base::Float));
            if let Some(f) =
                formal.filter(|f| !f.output && is_float && (f.ty.is_triple() || f.ty == Ty::Matrix))
            {
                let converted = self.temp(f.ty, self.varying(r));
                self.emit(bc::Inst::Move {
                    dst: converted,
                    src: r,
                });
                r = converted;
            }
            regs.push(r);
        }
        let import = self.import(b);
        let inherent = (b.name == "random" && !self.uniform_target)
            || b.flags & (flags::DERIV | flags::LIGHTING | flags::RENDERER) != 0;
        let varying = inherent || regs.iter().any(|r| self.varying(*r));
        let dst = match Ty::from_code(b.ret.as_bytes()[0]) {
            Some(Ty::Void) | None => None,
            Some(ty) => Some(self.temp(ty, varying)),
        };
        self.emit(bc::Inst::Call {
            import,
            dst,
            args: regs,
        });
        dst
    }

    fn inline(&mut self, id: DeclId, args: &[Expr], call: &Expr) -> Option<bc::Reg> {
        let Some(&f) = self.functions.get(&id) else {
            self.unsupported(call.span, "a call of a function defined elsewhere");
            return None;
        };
        if self.frames.len() >= MAX_INLINE_DEPTH {
            self.unsupported(
                call.span,
                "a function calling itself (RSL has no recursion)",
            );
            return None;
        }
        let mut binding = Vec::new();
        let params = f
            .params
            .iter()
            .flat_map(|g| g.names.iter().map(move |d| (g, d)));
        for ((group, decl), arg) in params.zip(args) {
            let ty = crate::check::declared_ty(&group.spec, decl);
            let reg = self.expr(arg, Some(ty))?;
            binding.push((decl.id, reg, group.spec.output, arg));
        }
        // Under a varying mask the body's locals are written per lane, so they vary too.
        let varying = self.facts.varying_functions.contains(&id)
            || self.varying_depth > 0
            || binding.iter().any(|(_, r, _, _)| self.varying(*r));
        let ret_ty = f.ret.as_ref().map_or(Ty::Void, |r| Ty::of(r.ty));
        let ret = (ret_ty != Ty::Void).then(|| self.temp(ret_ty, varying));
        self.vars.push(Default::default());
        for (decl, reg, output, arg) in binding {
            if output {
                if let Some(var) = self.facts.vars.get(&arg.id).cloned() {
                    self.written(&var);
                }
            }
            self.bind(decl, reg);
        }
        self.frames.push(Frame { ret, varying });
        let start = self.emit(bc::Inst::Function { end_at: 0 });
        self.block(&f.body);
        let end_at = self.emit(bc::Inst::FunctionEnd);
        self.code()[start as usize] = bc::Inst::Function { end_at };
        self.frames.pop();
        self.vars.pop();
        ret
    }

    /// `type ["space"] expr`.
    fn cast(&mut self, to: Ty, space: Option<&str>, operand: &Expr, e: &Expr) -> Option<bc::Reg> {
        let v = self.expr(operand, Some(to))?;
        let from = self.program.register(v).map(|r| r.ty);
        let varying = self.varying(v);
        let value = if from == Some(bc_type(to)) {
            v
        } else {
            let dst = self.temp(to, varying);
            self.emit(bc::Inst::Move { dst, src: v });
            dst
        };
        let Some(space) = space else {
            return Some(value);
        };
        let (name, codes, target) = match to {
            Ty::Point => ("transform", "ssp", "current"),
            Ty::Vector => ("vtransform", "ssv", "current"),
            Ty::Normal => ("ntransform", "ssn", "current"),
            Ty::Color => ("ctransform", "ssc", "rgb"),
            Ty::Matrix => ("mtransform", "ssm", "current"),
            _ => {
                self.unsupported(e.span, "a coordinate space on this type");
                return None;
            }
        };
        let Some(b) = BUILTINS.iter().find(|b| b.name == name && b.args == codes) else {
            self.unsupported(e.span, "this coordinate-space cast");
            return None;
        };
        let (from_space, to_space) = (self.string(space), self.string(target));
        let import = self.import(b);
        let dst = self.temp(to, varying);
        self.emit(bc::Inst::Call {
            import,
            dst: Some(dst),
            args: vec![from_space, to_space, value],
        });
        Some(dst)
    }
}

impl Lower<'_, '_> {
    /// Whether `e` will vary, known before it is lowered (a loop's test decides whether the
    /// whole loop runs under a varying mask).
    pub(super) fn varies(&self, e: &Expr) -> bool {
        match &e.kind {
            ExprKind::Number(_) | ExprKind::Str(_) => false,
            ExprKind::Name(_) => match self.facts.vars.get(&e.id) {
                Some(var) => match self.vars.iter().rev().find_map(|m| m.get(var)) {
                    Some(r) => self.varying(*r),
                    None => match var {
                        Var::Global(name) => {
                            crate::globals::global(self.shader, name).is_some_and(|g| g.varying)
                        }
                        Var::Declared(_) => true,
                    },
                },
                None => true,
            },
            ExprKind::Tuple(items) | ExprKind::Array(items) => items.iter().any(|i| self.varies(i)),
            ExprKind::Unary(_, a) | ExprKind::Cast { expr: a, .. } => self.varies(a),
            ExprKind::Binary(_, a, b) | ExprKind::Index(a, b) | ExprKind::Assign(_, a, b) => {
                self.varies(a) || self.varies(b)
            }
            ExprKind::Cond(c, a, b) => self.varies(c) || self.varies(a) || self.varies(b),
            ExprKind::Call(_, args) => {
                let inherent = match self.facts.calls.get(&e.id) {
                    Some(Callee::Builtin(b)) => {
                        b.name == "random"
                            || b.flags & (flags::DERIV | flags::LIGHTING | flags::RENDERER) != 0
                    }
                    _ => false,
                };
                inherent || args.iter().any(|a| self.varies(a))
            }
        }
    }
}
