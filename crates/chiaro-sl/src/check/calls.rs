//! Calls: user functions by their declared parameters, built-ins by the overloads of the
//! one signature table, chosen by argument types and then by the type the result is wanted
//! as (`float f = noise(P)` and `color c = noise(P)` call different functions).

use chiaro_diag::{Diagnostic, Span};

use super::{Callee, Checker};
use crate::ast::*;
use crate::builtins::{formals, overloads, Builtin, Formal, BUILTINS};
use crate::types::{convert, Convert, Ty};

/// How many arguments a built-in accepts: `min`, and `max` (`None`: no limit).
fn arity(codes: &str) -> (usize, Option<usize>) {
    let (formals, pairs) = formals(codes);
    let min = formals.iter().filter(|f| !f.optional).count();
    let unlimited = pairs || formals.iter().any(|f| f.repeat);
    (min, (!unlimited).then_some(formals.len()))
}

fn describe_arities(arities: &[(usize, Option<usize>)]) -> String {
    let mut words: Vec<String> = Vec::new();
    for &(min, max) in arities {
        let w = match max {
            Some(m) if m == min => format!("{m}"),
            Some(m) => format!("{min} to {m}"),
            None => format!("{min} or more"),
        };
        if !words.contains(&w) {
            words.push(w);
        }
    }
    let last = words.pop().unwrap_or_default();
    let list = if words.is_empty() {
        last
    } else {
        format!("{} or {last}", words.join(", "))
    };
    let one = arities.iter().all(|&a| a == (1, Some(1)));
    format!("{list} argument{}", if one { "" } else { "s" })
}

/// The formal for argument `i`, repeating the last repeatable one.
fn formal_at(formals: &[Formal], i: usize) -> Option<Formal> {
    formals
        .get(i)
        .copied()
        .or_else(|| formals.last().copied().filter(|f| f.repeat))
}

/// How well `args` fit `b`: `None` when they do not, otherwise a score (exact matches count
/// more than promotions).
fn fit(b: &Builtin, args: &[Option<Ty>]) -> Option<u32> {
    let (min, max) = arity(b.args);
    if args.len() < min || max.is_some_and(|m| args.len() > m) {
        return None;
    }
    let (formals, pairs) = formals(b.args);
    let mut score = 0;
    for (i, arg) in args.iter().enumerate() {
        let Some(formal) = formal_at(&formals, i) else {
            // The name/value list: any values.
            debug_assert!(pairs);
            continue;
        };
        let Some(arg) = arg else {
            continue;
        };
        match convert(*arg, formal.ty) {
            Convert::Yes if *arg == formal.ty => score += 2,
            Convert::Yes => score += 1,
            Convert::Warn if !formal.output => {}
            _ => return None,
        }
    }
    Some(score)
}

fn is_lvalue(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Name(_) => true,
        ExprKind::Index(base, _) => matches!(base.kind, ExprKind::Name(_)),
        _ => false,
    }
}

/// `noise(float, float) -> float`, for lists of candidates.
fn describe_builtin(b: &Builtin) -> String {
    let (formals, pairs) = formals(b.args);
    let mut args: Vec<String> = formals
        .iter()
        .map(|f| {
            let mut s = String::new();
            if f.output {
                s.push_str("output ");
            }
            s.push_str(&f.ty.to_string());
            if f.optional {
                s.push('?');
            }
            if f.repeat {
                s.push_str(", ...");
            }
            s
        })
        .collect();
    if pairs {
        args.push("\"name\", value...".into());
    }
    let ret = Ty::from_code(b.ret.as_bytes()[0]).unwrap_or(Ty::Void);
    format!("{}({}) -> {ret}", b.name, args.join(", "))
}

impl Checker<'_> {
    pub(super) fn call(
        &mut self,
        id: ExprId,
        f: &Ident,
        args: &[Expr],
        span: Span,
        expected: Option<Ty>,
    ) -> Option<Ty> {
        let types: Vec<Option<Ty>> = args.iter().map(|a| self.expr(a)).collect();
        self.note_call(&f.name);
        if let Some(user) = self.function_known(&f.name).cloned() {
            if user.params.len() != args.len() {
                let n = user.params.len();
                let d = Diagnostic::error(
                    "SL0403",
                    format!(
                        "`{}` takes {n} argument{}, given {}",
                        f.name,
                        if n == 1 { "" } else { "s" },
                        args.len()
                    ),
                )
                .at(span, "")
                .also(user.span, "defined here");
                self.emit(d);
                return Some(user.ret);
            }
            for ((arg, ty), &(param, output)) in args.iter().zip(&types).zip(&user.params) {
                if output && !is_lvalue(arg) {
                    self.output_argument(&f.name, arg);
                }
                if let Some(ty) = ty {
                    self.conversion(
                        *ty,
                        param,
                        arg.span,
                        &format!("the argument of `{}`", f.name),
                    );
                }
            }
            self.facts.calls.insert(id, Callee::User(user.id));
            return Some(user.ret);
        }
        let name = match crate::builtins::renamed(&f.name) {
            Some(new) => {
                let d = Diagnostic::warning(
                    "SL0513",
                    format!("`{}` is the old name of `{new}`", f.name),
                )
                .at(f.span, "")
                .note(format!(
                    "call `{new}`: the compilers of today know only that name"
                ));
                self.emit(d);
                new
            }
            None => &f.name,
        };
        let candidates: Vec<&Builtin> = overloads(name).collect();
        if candidates.is_empty() {
            let names = BUILTINS.iter().map(|b| b.name).chain(
                self.scopes
                    .iter()
                    .flat_map(|s| s.functions.keys().map(|k| &**k)),
            );
            let mut d = Diagnostic::error("SL0402", format!("unknown function `{}`", f.name))
                .at(f.span, "");
            if let Some(s) = chiaro_diag::closest(&f.name, names) {
                d = d.note(format!("did you mean `{s}`?"));
            }
            self.emit(d);
            return None;
        }
        let arities: Vec<(usize, Option<usize>)> =
            candidates.iter().map(|b| arity(b.args)).collect();
        if !arities
            .iter()
            .any(|&(min, max)| args.len() >= min && max.is_none_or(|m| args.len() <= m))
        {
            let wanted = describe_arities(&arities);
            self.error(
                "SL0403",
                span,
                format!("`{}` takes {wanted}, given {}", f.name, args.len()),
            );
            return None;
        }
        let ret = |b: &Builtin| Ty::from_code(b.ret.as_bytes()[0]).unwrap_or(Ty::Void);
        let best = candidates
            .iter()
            .filter_map(|b| fit(b, &types).map(|score| (b, score)))
            .max_by_key(|(b, score)| {
                let wanted = expected.is_some_and(|e| ret(b) == e);
                (
                    *score,
                    wanted,
                    std::cmp::Reverse(candidates.iter().position(|c| std::ptr::eq(*c, **b))),
                )
            })
            .map(|(b, _)| *b);
        let Some(chosen) = best else {
            let given: Vec<String> = types
                .iter()
                .map(|t| t.map_or_else(|| "?".to_owned(), |t| t.to_string()))
                .collect();
            let mut forms: Vec<String> = candidates.iter().map(|b| describe_builtin(b)).collect();
            forms.dedup();
            let d = Diagnostic::error(
                "SL0512",
                format!("no form of `{}` takes ({})", f.name, given.join(", ")),
            )
            .at(span, "")
            .note(format!("its forms: {}", forms.join("; ")));
            self.emit(d);
            return None;
        };
        self.facts.calls.insert(id, Callee::Builtin(chosen));
        // `point texture(...)`: no form gives a point, so the float one is read and its
        // value put in each component, which is seldom what was meant.
        let colour_form = candidates.iter().any(|b| ret(b) == Ty::Color);
        if let Some(wanted @ (Ty::Point | Ty::Vector | Ty::Normal)) = expected {
            if ret(chosen) == Ty::Float && colour_form {
                let d = Diagnostic::warning(
                    "SL0561",
                    format!(
                        "`{}` gives a float or a color, not a {wanted}: the float form is read, its one channel put in each component",
                        chosen.name
                    ),
                )
                .at(span, "")
                .note(format!(
                    "to read three channels, call `color {}(...)` and make the {wanted} of its components",
                    chosen.name
                ));
                self.emit(d);
            }
        }
        if matches!(chosen.name, "printf" | "format" | "ribprintf") {
            self.format_arguments(chosen.name, args, &types);
        }
        if chosen.name == "ribprintf" && self.kind.is_some_and(|k| k != ShaderKind::Procedure) {
            self.error(
                "SL0560",
                span,
                "`ribprintf` writes RIB from a `procedure` shader (AIR's), not from this one"
                    .into(),
            );
        }
        let (formals, _) = formals(chosen.args);
        for (i, arg) in args.iter().enumerate() {
            if formal_at(&formals, i).is_some_and(|f| f.output) && !is_lvalue(arg) {
                self.output_argument(&f.name, arg);
            }
        }
        Some(ret(chosen))
    }

    /// `printf("%f %c\n", x, c)`: the conversions of a literal format against the values
    /// after it (`%f`/`%g`/`%e`/`%d` a float, `%c` a colour, `%p` a point, vector or
    /// normal, `%m` a matrix, `%s` a string).
    fn format_arguments(&mut self, function: &str, args: &[Expr], types: &[Option<Ty>]) {
        let Some(Expr {
            kind: ExprKind::Str(format),
            span,
            ..
        }) = args.first()
        else {
            return;
        };
        let conversions = conversions(format);
        let values = &args[1..];
        if conversions.len() != values.len() {
            self.error(
                "SL0513",
                *span,
                format!(
                    "the format of `{function}` has {} conversion{} but {} value{} follow",
                    conversions.len(),
                    if conversions.len() == 1 { "" } else { "s" },
                    values.len(),
                    if values.len() == 1 { "" } else { "s" }
                ),
            );
            return;
        }
        for ((c, value), ty) in conversions.iter().zip(values).zip(&types[1..]) {
            let Some(ty) = ty else {
                continue;
            };
            let fits = match c {
                'f' | 'g' | 'e' | 'd' | 'i' => *ty == Ty::Float,
                'c' => *ty == Ty::Color,
                'p' => ty.is_geometric(),
                'm' => *ty == Ty::Matrix,
                's' => true,
                _ => false,
            };
            if !fits {
                self.error(
                    "SL0514",
                    value.span,
                    format!("`%{c}` does not print {}", super::article(*ty)),
                );
            }
        }
    }

    fn output_argument(&mut self, function: &str, arg: &Expr) {
        self.error(
            "SL0511",
            arg.span,
            format!(
                "`{function}` writes this argument: it must be a variable, not {}",
                what(arg)
            ),
        );
    }
}

/// The conversion letters of a C-style format, `%%` excluded.
fn conversions(format: &str) -> Vec<char> {
    let mut out = Vec::new();
    let mut chars = format.chars();
    while let Some(c) = chars.next() {
        if c != '%' {
            continue;
        }
        for d in chars.by_ref() {
            if d == '%' {
                break;
            }
            if d.is_ascii_alphabetic() {
                out.push(d);
                break;
            }
        }
    }
    out
}

fn what(e: &Expr) -> &'static str {
    match e.kind {
        ExprKind::Number(_) => "a number",
        ExprKind::Str(_) => "a string",
        ExprKind::Call(..) => "a call",
        _ => "an expression",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formals_and_arity_from_codes() {
        assert_eq!(arity("f"), (1, Some(1)));
        assert_eq!(arity("vvv?"), (2, Some(3)));
        assert_eq!(arity("ff*"), (2, None));
        assert_eq!(arity("sff."), (3, None));
        assert_eq!(arity("f[]f"), (2, Some(2)));
        let (f, pairs) = formals("vvfFF");
        assert!(!pairs);
        assert!(f[3].output && f[4].output && !f[2].output);
        assert_eq!(formals("F[]").0[0].ty, Ty::Float.array(None).unwrap());
        assert_eq!(
            describe_arities(&[arity("f"), arity("ff")]),
            "1 or 2 arguments"
        );
        assert_eq!(describe_arities(&[arity("f")]), "1 argument");
    }

    #[test]
    fn overloads_are_chosen_by_arguments_then_result() {
        let noise: Vec<&Builtin> = overloads("noise").collect();
        let best = |args: &[Option<Ty>], expected: Option<Ty>| {
            noise
                .iter()
                .filter_map(|b| fit(b, args).map(|s| (b, s)))
                .max_by_key(|(b, s)| {
                    (
                        expected.is_some_and(|e| Ty::from_code(b.ret.as_bytes()[0]) == Some(e)),
                        *s,
                    )
                })
                .map(|(b, _)| describe_builtin(b))
        };
        assert_eq!(
            best(&[Some(Ty::Point)], Some(Ty::Color)).unwrap(),
            "noise(point) -> color"
        );
        assert_eq!(
            best(&[Some(Ty::Float), Some(Ty::Float)], Some(Ty::Float)).unwrap(),
            "noise(float, float) -> float"
        );
        assert_eq!(best(&[Some(Ty::String)], None), None);
    }
}
