//! Requests from tokens, driven by each request's signature in the `chiaro-ri` table.
//!
//! The parser never gives up on a stream: an error is reported where it was found and the
//! parser skips to the next request name, so one bad line loses one request at most.

use chiaro_diag::{Diagnostic, Diagnostics, Span};
use chiaro_ri::{
    ArgKind, Call, Decl, DeclOrigin, Dictionary, Element, Param, ParamList, Request, ResolveError,
    StorageClass, Type, Value,
};

use crate::lexer::{decode_floats, ArrayEnd, LexError, Lexer, Tok};

/// An error already reported; the request it was in is abandoned.
struct Bad;

/// A value already reported as wrong but fully read: only that value is lost.
struct Rejected;

pub(crate) struct Parser<'s> {
    pub(crate) lex: Lexer<'s>,
}

fn lex_error(diag: &mut Diagnostics, e: LexError) -> Bad {
    diag.emit(Diagnostic::error(e.code, e.message).at(e.span, ""));
    Bad
}

impl<'s> Parser<'s> {
    pub(crate) fn new(lex: Lexer<'s>) -> Parser<'s> {
        Parser { lex }
    }

    /// The next well-formed request, or `None` at the end of the stream.
    pub(crate) fn next_request(
        &mut self,
        dict: &Dictionary,
        color_samples: usize,
        diag: &mut Diagnostics,
    ) -> Option<(Span, Call)> {
        while !diag.aborted() {
            let (tok, span) = match self.lex.next() {
                Ok(t) => t,
                Err(e) => {
                    lex_error(diag, e);
                    continue;
                }
            };
            let name = match &tok {
                Tok::Eof => return None,
                Tok::Name(n) => *n,
                Tok::Code(n) => n.as_str(),
                other => {
                    let d = Diagnostic::error(
                        "RIB0201",
                        format!("expected a request, found {}", other.describe()),
                    )
                    .at(span, "not a request name");
                    diag.emit(d);
                    self.skip_to_request(diag);
                    continue;
                }
            };
            let Some(request) = Request::from_name(name) else {
                let mut d = Diagnostic::error("RIB0202", format!("unknown request `{name}`"))
                    .at(span, "not a RenderMan request");
                if let Some(s) = chiaro_diag::closest(name, Request::rib_names()) {
                    d = d.note(format!("did you mean `{s}`?"));
                }
                diag.emit(d);
                self.skip_to_request(diag);
                continue;
            };
            match self.request(request, span, dict, color_samples, diag) {
                Ok(call) => return Some((span, call)),
                Err(Bad) => self.skip_to_request(diag),
            }
        }
        None
    }

    /// Skips tokens up to the next request name, reporting lexical errors on the way.
    fn skip_to_request(&mut self, diag: &mut Diagnostics) {
        loop {
            match self.lex.peek() {
                Ok((t, _)) if t.starts_request() => return,
                Ok(_) => {
                    let _ = self.lex.next();
                }
                Err(_) => {
                    if let Err(e) = self.lex.next() {
                        lex_error(diag, e);
                    }
                }
            }
        }
    }

    fn request(
        &mut self,
        request: Request,
        span: Span,
        dict: &Dictionary,
        color_samples: usize,
        diag: &mut Diagnostics,
    ) -> Result<Call, Bad> {
        let signature = request.signature();
        let mut args = Vec::with_capacity(signature.len());
        while args.len() < signature.len() {
            let i = args.len();
            match self.numeric_group(request, span, i, diag)? {
                Some(values) => args.extend(values),
                None => args.push(self.arg(request, span, i, signature[i], color_samples, diag)?),
            }
        }
        // `Attribute`'s and `Option`'s category scopes a few names declared for it alone
        // (`"divide" "u"`, not the primitive variable `u`).
        let scope = match (request, args.first()) {
            (Request::Attribute | Request::Option, Some(Value::Str(s))) => Some(s.clone()),
            _ => None,
        };
        let params = if request.takes_params() {
            self.params((request, scope.as_deref()), dict, color_samples, diag)?
        } else {
            ParamList::new()
        };
        Call::new(request, args, params).map_err(|message| {
            diag.emit(Diagnostic::error("RIB0299", message).at(span, ""));
            Bad
        })
    }

    fn peek(&mut self, diag: &mut Diagnostics) -> Result<(Tok<'s>, Span), Bad> {
        match self.lex.peek() {
            Ok(t) => Ok(t.clone()),
            Err(_) => match self.lex.next() {
                Err(e) => Err(lex_error(diag, e)),
                Ok(t) => Ok(t),
            },
        }
    }

    fn consume(&mut self) {
        let _ = self.lex.next();
    }

    /// One positional argument of the kind the signature asks for.
    fn arg(
        &mut self,
        request: Request,
        req_span: Span,
        index: usize,
        kind: ArgKind,
        color_samples: usize,
        diag: &mut Diagnostics,
    ) -> Result<Value, Bad> {
        let (tok, span) = self.peek(diag)?;
        let mismatch = |diag: &mut Diagnostics, found: &Tok<'_>, span: Span| {
            let names = request.arg_names();
            let d = if found.starts_request() || matches!(found, Tok::Str(_)) && kind.is_optional()
            {
                Diagnostic::error(
                    "RIB0203",
                    format!(
                        "`{}` needs {} arguments ({}), found {index}",
                        request.name(),
                        names.len(),
                        names.join(" ")
                    ),
                )
                .at(req_span, "")
                .also(span, format!("argument `{}` is missing here", names[index]))
            } else {
                Diagnostic::error(
                    "RIB0204",
                    format!(
                        "argument `{}` of `{}` must be {}, found {}",
                        names[index],
                        request.name(),
                        kind.describe(),
                        found.describe()
                    ),
                )
                .at(span, "")
                .also(req_span, "in this request")
            };
            diag.emit(d);
            Bad
        };
        let is_array = matches!(tok, Tok::Open | Tok::FloatArray(_));
        match kind {
            ArgKind::OptInts | ArgKind::OptFloats | ArgKind::OptStrs if !is_array => {
                Ok(kind.empty().unwrap_or(Value::Ints(Vec::new())))
            }
            ArgKind::Int | ArgKind::Handle => match tok {
                Tok::Int(i) => {
                    self.consume();
                    Ok(Value::Int(i))
                }
                Tok::Float(f) if f.fract() == 0.0 && f.abs() < 2.0e9 => {
                    self.consume();
                    Ok(Value::Int(f as i32))
                }
                Tok::Str(s) if kind == ArgKind::Handle => {
                    self.consume();
                    Ok(Value::Str(s.into_owned()))
                }
                Tok::Open => match self.array(Element::Int, diag)?.map_err(|_| Bad)? {
                    (Value::Ints(v), _) if v.len() == 1 => Ok(Value::Int(v[0])),
                    (_, end) => Err(mismatch(diag, &Tok::Open, span.to(end))),
                },
                other => Err(mismatch(diag, &other, span)),
            },
            ArgKind::Float => match tok {
                Tok::Int(_) | Tok::Float(_) => {
                    self.consume();
                    Ok(Value::Float(number(&tok)))
                }
                Tok::Open | Tok::FloatArray(_) => match self.float_array(diag)? {
                    (v, _) if v.len() == 1 => Ok(Value::Float(v[0])),
                    (_, end) => Err(mismatch(diag, &tok, span.to(end))),
                },
                other => Err(mismatch(diag, &other, span)),
            },
            ArgKind::Str => match tok {
                Tok::Str(s) => {
                    self.consume();
                    Ok(Value::Str(s.into_owned()))
                }
                Tok::Open => match self.array(Element::String, diag)?.map_err(|_| Bad)? {
                    (Value::Strs(mut v), _) if v.len() == 1 => Ok(Value::Str(v.remove(0))),
                    (_, end) => Err(mismatch(diag, &Tok::Open, span.to(end))),
                },
                other => Err(mismatch(diag, &other, span)),
            },
            ArgKind::Ints | ArgKind::OptInts => match tok {
                Tok::Int(i) => {
                    self.consume();
                    Ok(Value::Ints(vec![i]))
                }
                Tok::Open | Tok::FloatArray(_) => {
                    Ok(self.array(Element::Int, diag)?.map_err(|_| Bad)?.0)
                }
                other => Err(mismatch(diag, &other, span)),
            },
            ArgKind::Strs | ArgKind::OptStrs => match tok {
                Tok::Str(s) => {
                    self.consume();
                    Ok(Value::Strs(vec![s.into_owned()]))
                }
                Tok::Open => Ok(self.array(Element::String, diag)?.map_err(|_| Bad)?.0),
                other => Err(mismatch(diag, &other, span)),
            },
            ArgKind::Floats | ArgKind::OptFloats if is_array => {
                Ok(Value::Floats(self.float_array(diag)?.0))
            }
            ArgKind::Color | ArgKind::Basis if is_array => {
                let (v, end) = self.float_array(diag)?;
                if kind == ArgKind::Basis && v.len() != 16 {
                    let d = Diagnostic::error(
                        "RIB0205",
                        format!("a basis matrix needs 16 numbers, found {}", v.len()),
                    )
                    .at(span.to(end), "");
                    diag.emit(d);
                    return Err(Bad);
                }
                Ok(Value::Floats(v))
            }
            ArgKind::FloatN(n) if is_array => {
                let (v, end) = self.float_array(diag)?;
                if v.len() != n {
                    let d = Diagnostic::error(
                        "RIB0205",
                        format!(
                            "argument `{}` of `{}` must be {n} numbers, found {}",
                            request.arg_names()[index],
                            request.name(),
                            v.len()
                        ),
                    )
                    .at(span.to(end), "")
                    .also(req_span, "in this request");
                    diag.emit(d);
                    return Err(Bad);
                }
                Ok(Value::Floats(v))
            }
            ArgKind::Basis => match tok {
                Tok::Str(s) => {
                    self.consume();
                    Ok(Value::Str(s.into_owned()))
                }
                other => Err(mismatch(diag, &other, span)),
            },
            ArgKind::Floats | ArgKind::OptFloats | ArgKind::Color | ArgKind::FloatN(_) => {
                let n = match kind {
                    ArgKind::FloatN(n) => n,
                    ArgKind::Color => color_samples,
                    _ => 1,
                };
                let mut v = Vec::with_capacity(n);
                while v.len() < n {
                    match self.peek(diag)? {
                        (t @ (Tok::Int(_) | Tok::Float(_)), _) => {
                            self.consume();
                            v.push(number(&t));
                        }
                        (other, at) => {
                            let d = Diagnostic::error(
                                "RIB0205",
                                format!(
                                    "argument `{}` of `{}` must be {}, found {} numbers",
                                    request.arg_names()[index],
                                    request.name(),
                                    kind.describe(),
                                    v.len()
                                ),
                            )
                            .at(req_span, "")
                            .also(at, format!("found {} here", other.describe()));
                            diag.emit(d);
                            return Err(Bad);
                        }
                    }
                }
                Ok(Value::Floats(v))
            }
        }
    }

    /// The fixed numeric arguments from `index` on written as one bracketed group
    /// (`DetailRange [0 0 10 20]`, `Translate [1 2 3]`, `Format [640 480 1]`), which PRMan
    /// reads as if the brackets were not there; accepted silently, as the reader accepts a
    /// lone number in brackets. The group holds either the argument at `index` alone or the
    /// whole run of numeric arguments that starts there: any other length would leave it
    /// unclear which arguments it meant, so it is reported. `None` (nothing read) when the
    /// next token is not an array or the run is a single argument: `arg` reads those.
    fn numeric_group(
        &mut self,
        request: Request,
        req_span: Span,
        index: usize,
        diag: &mut Diagnostics,
    ) -> Result<Option<Vec<Value>>, Bad> {
        let kinds = request.signature();
        let run = kinds[index..]
            .iter()
            .take_while(|k| fixed_numbers(**k).is_some())
            .count();
        if run < 2 {
            return Ok(None);
        }
        let (tok, span) = self.peek(diag)?;
        if !matches!(tok, Tok::Open | Tok::FloatArray(_)) {
            return Ok(None);
        }
        let (numbers, end) = self.float_array(diag)?;
        let span = span.to(end);
        let width = |kinds: &[ArgKind]| kinds.iter().filter_map(|&k| fixed_numbers(k)).sum();
        let own: usize = width(&kinds[index..=index]);
        let total: usize = width(&kinds[index..index + run]);
        let count = match numbers.len() {
            n if n == own => 1,
            n if n == total => run,
            n => {
                let names = &request.arg_names()[index..index + run];
                let d = Diagnostic::error(
                    "RIB0205",
                    format!(
                        "a bracketed group at argument `{}` of `{}` must hold {own} {} ({}) or \
                         {total} ({}), found {n}",
                        names[0],
                        request.name(),
                        if own == 1 { "number" } else { "numbers" },
                        names[0],
                        names.join(" ")
                    ),
                )
                .at(span, "")
                .also(req_span, "in this request");
                diag.emit(d);
                return Err(Bad);
            }
        };
        let mut rest = numbers.as_slice();
        let mut values = Vec::with_capacity(count);
        for (&kind, name) in kinds[index..index + count]
            .iter()
            .zip(&request.arg_names()[index..])
        {
            let (taken, left) = rest.split_at(fixed_numbers(kind).unwrap_or(0));
            rest = left;
            values.push(match kind {
                ArgKind::Int => match taken[0] {
                    f if f.fract() == 0.0 && f.abs() < 2.0e9 => Value::Int(f as i32),
                    f => {
                        let d = Diagnostic::error(
                            "RIB0204",
                            format!(
                                "argument `{name}` of `{}` must be an integer, found {f}",
                                request.name()
                            ),
                        )
                        .at(span, "")
                        .also(req_span, "in this request");
                        diag.emit(d);
                        return Err(Bad);
                    }
                },
                ArgKind::Float => Value::Float(taken[0]),
                _ => Value::Floats(taken.to_vec()),
            });
        }
        Ok(Some(values))
    }

    fn fraction(&mut self, diag: &mut Diagnostics, at: Span) -> Rejected {
        diag.emit(Diagnostic::error("RIB0207", "expected an integer, found a fraction").at(at, ""));
        Rejected
    }

    /// A bracketed or binary array of floats; the token at the lexer is `[` or a binary array.
    fn float_array(&mut self, diag: &mut Diagnostics) -> Result<(Vec<f32>, Span), Bad> {
        match self.array(Element::Float, diag)?.map_err(|_| Bad)? {
            (Value::Floats(v), end) => Ok((v, end)),
            (_, end) => Ok((Vec::new(), end)),
        }
    }

    /// An array whose elements are `element`; the next token is `[` or a binary float array.
    /// Returns the value and the span of its last token.
    fn array(
        &mut self,
        element: Element,
        diag: &mut Diagnostics,
    ) -> Result<Result<(Value, Span), Rejected>, Bad> {
        let (open, open_span) = self.lex.next().map_err(|e| lex_error(diag, e))?;
        if let Tok::FloatArray(bytes) = open {
            let mut v = Vec::with_capacity(bytes.len() / 4);
            decode_floats(bytes, &mut v);
            if element == Element::Float {
                return Ok(Ok((Value::Floats(v), open_span)));
            }
            if v.iter().any(|f| f.fract() != 0.0) {
                return Ok(Err(self.fraction(diag, open_span)));
            }
            return Ok(Ok((
                Value::Ints(v.iter().map(|&f| f as i32).collect()),
                open_span,
            )));
        }
        let unexpected = |diag: &mut Diagnostics, at: Span| {
            let d = Diagnostic::error(
                "RIB0206",
                format!("array of {} is not closed with `]`", element_words(element)),
            )
            .at(at, "unexpected here")
            .also(open_span, "array opened here");
            diag.emit(d);
            Bad
        };
        match element {
            Element::Float => {
                let mut v = Vec::new();
                match self
                    .lex
                    .float_array(&mut v)
                    .map_err(|e| lex_error(diag, e))?
                {
                    ArrayEnd::Closed => {
                        let end = self.lex.span(self.lex.offset() - 1, self.lex.offset());
                        Ok(Ok((Value::Floats(v), end)))
                    }
                    ArrayEnd::Unexpected(at) => Err(unexpected(diag, at)),
                }
            }
            Element::Int => {
                let (mut v, mut bad) = (Vec::new(), Vec::new());
                let end = self
                    .lex
                    .int_array(&mut v, &mut bad)
                    .map_err(|e| lex_error(diag, e))?;
                match end {
                    ArrayEnd::Closed => match bad.first() {
                        Some(&at) => Ok(Err(self.fraction(diag, at))),
                        None => {
                            let end = self.lex.span(self.lex.offset() - 1, self.lex.offset());
                            Ok(Ok((Value::Ints(v), end)))
                        }
                    },
                    ArrayEnd::Unexpected(at) => Err(unexpected(diag, at)),
                }
            }
            Element::String => {
                let mut v = Vec::new();
                loop {
                    // A request name ends the array early; leave it for resynchronisation.
                    if let Ok((t, at)) = self.lex.peek() {
                        if t.starts_request() {
                            let at = *at;
                            return Err(unexpected(diag, at));
                        }
                    }
                    match self.lex.next().map_err(|e| lex_error(diag, e))? {
                        (Tok::Str(s), _) => v.push(s.into_owned()),
                        (Tok::Close, end) => return Ok(Ok((Value::Strs(v), end))),
                        (_, at) => return Err(unexpected(diag, at)),
                    }
                }
            }
        }
    }

    /// The parameter list after the positional arguments.
    fn params(
        &mut self,
        (request, scope): (Request, Option<&str>),
        dict: &Dictionary,
        color_samples: usize,
        diag: &mut Diagnostics,
    ) -> Result<ParamList, Bad> {
        let mut list = ParamList::new();
        loop {
            let (tok, span) = self.peek(diag)?;
            let token = match tok {
                t if t.starts_request() => return Ok(list),
                Tok::Str(s) => s,
                other => {
                    let d = Diagnostic::error(
                        "RIB0208",
                        format!(
                            "expected a parameter name (a string) in `{}`, found {}",
                            request.name(),
                            other.describe()
                        ),
                    )
                    .at(span, "");
                    diag.emit(d);
                    self.skip_value(diag)?;
                    continue;
                }
            };
            self.consume();
            if let Some(param) = self.param((&token, scope), span, dict, color_samples, diag)? {
                list.push(param);
            }
        }
    }

    /// One parameter's value; `None` when it was reported and dropped.
    fn param(
        &mut self,
        (token, scope): (&str, Option<&str>),
        span: Span,
        dict: &Dictionary,
        color_samples: usize,
        diag: &mut Diagnostics,
    ) -> Result<Option<Param>, Bad> {
        let (name, decl, origin) = match dict.resolve_in(scope, token) {
            Ok(r) => {
                let origin = if r.inline {
                    DeclOrigin::Inline
                } else {
                    DeclOrigin::Dictionary
                };
                (r.name.to_owned(), Some(r.decl), origin)
            }
            Err(ResolveError::Malformed(e)) => {
                let d = Diagnostic::error(
                    "RIB0209",
                    format!("malformed declaration in parameter \"{token}\": {}", e.0),
                )
                .at(span, "");
                diag.emit(d);
                self.skip_value(diag)?;
                return Ok(None);
            }
            Err(ResolveError::Undeclared { suggestion }) => {
                let mut d =
                    Diagnostic::warning("RIB0210", format!("undeclared parameter `{token}`"))
                        .at(span, "no `Declare` for this name")
                        .note(format!(
                        "declare it (`Declare \"{token}\" \"uniform float\"`) or write its type \
                         inline (\"uniform float {token}\"); its values are kept as written"
                    ));
                if let Some(s) = suggestion {
                    d = d.note(format!("did you mean `{s}`?"));
                }
                diag.emit(d);
                (token.trim().to_owned(), None, DeclOrigin::Undeclared)
            }
        };
        let (tok, at) = self.peek(diag)?;
        if tok.starts_request() {
            let d = Diagnostic::error("RIB0211", format!("parameter `{name}` has no value"))
                .at(span, "")
                .also(at, "the next request starts here");
            diag.emit(d);
            return Ok(None);
        }
        let found = self.found_element(&tok);
        let element = match decl {
            Some(d) => d.ty.element(),
            None => found.unwrap_or(Element::Float),
        };
        let numeric = |e: Element| e != Element::String;
        let value = match (element, &tok) {
            _ if found.is_some_and(|f| numeric(f) != numeric(element)) => {
                let ty = decl.map_or_else(String::new, |d| d.to_string());
                let what = found.map_or("", element_words);
                let d = Diagnostic::error(
                    "RIB0212",
                    format!("parameter `{name}` is `{ty}`, but its value is an array of {what}"),
                )
                .at(at, "")
                .also(span, "parameter named here");
                diag.emit(d);
                self.skip_value(diag)?;
                return Ok(None);
            }
            (_, Tok::Open) | (Element::Float | Element::Int, Tok::FloatArray(_)) => {
                match self.array(element, diag)? {
                    Ok((value, _)) => value,
                    Err(Rejected) => return Ok(None),
                }
            }
            (Element::Float, Tok::Int(_) | Tok::Float(_)) => {
                self.consume();
                Value::Floats(vec![number(&tok)])
            }
            (Element::Int, Tok::Int(i)) => {
                self.consume();
                Value::Ints(vec![*i])
            }
            (Element::String, Tok::Str(s)) => {
                let s = s.clone().into_owned();
                self.consume();
                Value::Strs(vec![s])
            }
            _ => {
                let ty = decl.map_or_else(|| "undeclared".to_owned(), |d| format!("`{d}`"));
                let d = Diagnostic::error(
                    "RIB0212",
                    format!(
                        "parameter `{name}` is {ty}, but its value is {}",
                        tok.describe()
                    ),
                )
                .at(at, "")
                .also(span, "parameter named here");
                diag.emit(d);
                self.skip_value(diag)?;
                return Ok(None);
            }
        };
        let decl = match decl {
            Some(d) => d,
            None => {
                let ty = if element == Element::String {
                    Type::String
                } else {
                    Type::Float
                };
                Decl::new(StorageClass::Uniform, ty, value.len().max(1) as u32)
            }
        };
        if value.is_empty() {
            let d = Diagnostic::error("RIB0213", format!("parameter `{name}` has no values"))
                .at(span, "");
            diag.emit(d);
            return Ok(None);
        }
        let per_item = decl.values_per_item(color_samples).max(1);
        if value.len() % per_item != 0 {
            let d = Diagnostic::error(
                "RIB0213",
                format!(
                    "parameter `{name}` (`{decl}`) needs a multiple of {per_item} values, found {}",
                    value.len()
                ),
            )
            .at(span, "");
            diag.emit(d);
            return Ok(None);
        }
        Ok(Some(Param {
            name,
            decl,
            origin,
            value,
        }))
    }

    /// The element type a value holds, from its first element; `None` for an empty array
    /// or a token that is not a value.
    fn found_element(&mut self, tok: &Tok<'_>) -> Option<Element> {
        let first = match tok {
            Tok::Open => self.lex.peek_second()?,
            other => other.clone(),
        };
        match first {
            Tok::Str(_) => Some(Element::String),
            Tok::Int(_) | Tok::Float(_) | Tok::FloatArray(_) => Some(Element::Float),
            _ => None,
        }
    }

    /// Skips one value (a token, or a whole bracketed array).
    fn skip_value(&mut self, diag: &mut Diagnostics) -> Result<(), Bad> {
        let (tok, _) = self.peek(diag)?;
        if tok.starts_request() {
            return Ok(());
        }
        self.consume();
        if tok == Tok::Open {
            loop {
                match self.lex.peek() {
                    Ok((t, _)) if t.starts_request() => return Ok(()),
                    _ => match self.lex.next() {
                        Ok((Tok::Close, _)) => return Ok(()),
                        Ok(_) => {}
                        Err(e) => {
                            lex_error(diag, e);
                        }
                    },
                }
            }
        }
        Ok(())
    }
}

fn number(tok: &Tok<'_>) -> f32 {
    match tok {
        Tok::Int(i) => *i as f32,
        Tok::Float(f) => *f,
        _ => 0.0,
    }
}

/// How many numbers a fixed argument is made of, for the kinds a bracketed group of numbers
/// may supply (`numeric_group`); `None` for the others.
fn fixed_numbers(kind: ArgKind) -> Option<usize> {
    match kind {
        ArgKind::Int | ArgKind::Float => Some(1),
        ArgKind::FloatN(n) => Some(n),
        _ => None,
    }
}

fn element_words(e: Element) -> &'static str {
    match e {
        Element::Int => "integers",
        Element::Float => "numbers",
        Element::String => "strings",
    }
}

#[cfg(test)]
mod tests {
    use chiaro_diag::Diagnostics;
    use chiaro_ri::{Call, Recorder};

    use crate::{Reader, ReaderOptions};

    fn read(src: &str) -> (Vec<Call>, Vec<String>) {
        let mut diag = Diagnostics::collecting();
        let mut rec = Recorder::default();
        Reader::new(ReaderOptions::default()).read_bytes(
            "t.rib",
            src.as_bytes().to_vec(),
            &mut rec,
            &mut diag,
        );
        let calls = rec.into_calls().into_iter().map(|(_, c)| c).collect();
        (calls, diag.short_lines())
    }

    #[test]
    fn bracketed_fixed_arguments_read_as_bare_ones() {
        let bracketed = "Format [640 480 1]\nScreenWindow [-1 1 -0.75 0.75]\n\
            CropWindow [0 1 0 1]\nClipping [0.1 100]\nPixelFilter \"gaussian\" [2 2]\n\
            Quantize \"rgba\" [255 0 255 0.5]\nWorldBegin\nDetailRange [0 0 10 20]\n\
            TextureCoordinates [0 0 1 0 0 1 1 1]\nTranslate [1 2 3]\nRotate [90 0 0 1]\n\
            Hyperboloid [0 0 0 1 1 1 360]\nHyperboloid [0 0 0] [1 1 1] 360\n\
            Sphere [1] -1 1 360\nSides [2]\nBound [0 1 0 1 0 1]\nWorldEnd\n";
        let bare = "Format 640 480 1\nScreenWindow -1 1 -0.75 0.75\nCropWindow 0 1 0 1\n\
            Clipping 0.1 100\nPixelFilter \"gaussian\" 2 2\nQuantize \"rgba\" 255 0 255 0.5\n\
            WorldBegin\nDetailRange 0 0 10 20\nTextureCoordinates 0 0 1 0 0 1 1 1\n\
            Translate 1 2 3\nRotate 90 0 0 1\nHyperboloid 0 0 0 1 1 1 360\n\
            Hyperboloid 0 0 0 1 1 1 360\nSphere 1 -1 1 360\nSides 2\nBound 0 1 0 1 0 1\n\
            WorldEnd\n";
        let (got, diags) = read(bracketed);
        assert_eq!(diags, Vec::<String>::new());
        assert_eq!(got, read(bare).0);
    }

    #[test]
    fn a_bracketed_group_of_another_length_is_reported_and_reading_goes_on() {
        let (calls, diags) = read(
            "DetailRange [0 0 10]\nFormat [640.5 480 1]\nTranslate [1 2] 3\nSphere 1 -1 1 360\n",
        );
        assert_eq!(
            diags,
            [
                "t.rib:1:13: error[RIB0205]: a bracketed group at argument `offlow` of \
                 `DetailRange` must hold 1 number (offlow) or 4 (offlow onlow onhigh offhigh), \
                 found 3",
                "t.rib:2:8: error[RIB0204]: argument `xresolution` of `Format` must be an \
                 integer, found 640.5",
                "t.rib:3:11: error[RIB0205]: a bracketed group at argument `dx` of `Translate` \
                 must hold 1 number (dx) or 3 (dx dy dz), found 2",
            ]
        );
        assert_eq!(calls.len(), 1);
    }
}
