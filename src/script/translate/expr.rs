//! Expressions: numbers and truth values, variables (locals, params, `PI`, `E`, `time`),
//! operators, and calls (through [`Translator::call`]); typed float or bool.

use super::glsl::{float_literal, local_name, Body};
use super::{err, TranslateError, Translator, Ty};
use crate::uniforms;
use rhai::{Expr, Position, Stmt};

impl<'a> Translator<'a> {
    pub(super) fn float_expr(&mut self, b: &mut Body, e: &Expr) -> Result<String, TranslateError> {
        match self.expr(b, e)? {
            (v, Ty::Float) => Ok(v),
            (_, Ty::Bool) => Err(err(
                e.position(),
                "expected a number, found a true/false value",
            )),
        }
    }

    pub(super) fn bool_expr(&mut self, b: &mut Body, e: &Expr) -> Result<String, TranslateError> {
        match self.expr(b, e)? {
            (v, Ty::Bool) => Ok(v),
            (_, Ty::Float) => Err(err(
                e.position(),
                "expected a condition (a comparison), found a number",
            )),
        }
    }

    /// One expression, typed: constants and names here, each other kind GLSL has in its own
    /// function, the rest errors.
    pub(super) fn expr(&mut self, b: &mut Body, e: &Expr) -> Result<(String, Ty), TranslateError> {
        match e {
            Expr::FloatConstant(f, pos) => {
                if !(**f as f32).is_finite() {
                    return Err(err(
                        *pos,
                        format!("{} is beyond what a GLSL float holds (about 3.4e38)", **f),
                    ));
                }
                Ok((float_literal(**f), Ty::Float))
            }
            Expr::IntegerConstant(i, _) => Ok((float_literal(*i as f64), Ty::Float)),
            Expr::BoolConstant(v, _) => Ok((v.to_string(), Ty::Bool)),
            Expr::Variable(v, _, pos) => self.variable(b, v.1.as_str(), *pos),
            Expr::And(list, _) => self.logic(b, list, "&&"),
            Expr::Or(list, _) => self.logic(b, list, "||"),
            Expr::Stmt(block) => self.block_value(b, block.statements(), e.position()),
            Expr::FnCall(call, pos) => self.call(b, call, *pos),
            other => Err(untranslatable(other)),
        }
    }

    /// A local, a param's uniform, `PI`, `E` or `time`.
    fn variable(
        &mut self,
        b: &mut Body,
        name: &str,
        pos: Position,
    ) -> Result<(String, Ty), TranslateError> {
        if let Some(ty) = b.lookup(name) {
            return Ok((local_name(name), ty));
        }
        if self.params.contains(name) {
            return Ok((uniforms::param_uniform(name), Ty::Float));
        }
        match name {
            "PI" => Ok((float_literal(std::f64::consts::PI), Ty::Float)),
            "E" => Ok((float_literal(std::f64::consts::E), Ty::Float)),
            "time" => Ok((uniforms::TIME.to_string(), Ty::Float)),
            _ => Err(err(pos, format!("unknown variable `{name}`"))),
        }
    }

    /// `a && b && ...` or `a || b || ...` over conditions.
    fn logic(
        &mut self,
        b: &mut Body,
        list: &[Expr],
        op: &str,
    ) -> Result<(String, Ty), TranslateError> {
        let parts = list
            .iter()
            .map(|x| self.bool_expr(b, x))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((format!("({})", parts.join(&format!(" {op} "))), Ty::Bool))
    }

    /// A block used as a value: only an `if`, hoisted into a temp.
    fn block_value(
        &mut self,
        b: &mut Body,
        stmts: &[Stmt],
        at: Position,
    ) -> Result<(String, Ty), TranslateError> {
        match stmts {
            [s @ Stmt::If(..)] => {
                let t = b.temp();
                b.line(&format!("float {t};"));
                self.if_value(b, s, &t)?;
                Ok((t, Ty::Float))
            }
            _ => Err(err(at, "this block can't be used as a value in GLSL")),
        }
    }

    pub(super) fn operator(
        &mut self,
        b: &mut Body,
        op: &str,
        args: &[Expr],
        pos: Position,
    ) -> Result<(String, Ty), TranslateError> {
        match (op, args) {
            ("-", [a]) => Ok((format!("(-{})", self.float_expr(b, a)?), Ty::Float)),
            ("+", [a]) => Ok((self.float_expr(b, a)?, Ty::Float)),
            ("!", [a]) => Ok((format!("(!{})", self.bool_expr(b, a)?), Ty::Bool)),
            ("+" | "-" | "*" | "/", [l, r]) => {
                let (l, r) = (self.float_expr(b, l)?, self.float_expr(b, r)?);
                Ok((format!("({l} {op} {r})"), Ty::Float))
            }
            ("**", [l, r]) => Ok((
                format!(
                    "pow({}, {})",
                    self.float_expr(b, l)?,
                    self.float_expr(b, r)?
                ),
                Ty::Float,
            )),
            ("%", [l, r]) => Ok((
                format!(
                    "relief_mod({}, {})",
                    self.float_expr(b, l)?,
                    self.float_expr(b, r)?
                ),
                Ty::Float,
            )),
            ("<" | "<=" | ">" | ">=", [l, r]) => {
                let (l, r) = (self.float_expr(b, l)?, self.float_expr(b, r)?);
                Ok((format!("({l} {op} {r})"), Ty::Bool))
            }
            ("==" | "!=", [l, r]) => {
                let (lv, lt) = self.expr(b, l)?;
                let (rv, rt) = self.expr(b, r)?;
                if lt != rt {
                    return Err(err(
                        pos,
                        format!("`{op}` compares a number with a true/false value"),
                    ));
                }
                Ok((format!("({lv} {op} {rv})"), Ty::Bool))
            }
            ("&&" | "||", [l, r]) => {
                let (l, r) = (self.bool_expr(b, l)?, self.bool_expr(b, r)?);
                Ok((format!("({l} {op} {r})"), Ty::Bool))
            }
            _ => Err(err(
                pos,
                format!("the operator `{op}` can't be translated to GLSL"),
            )),
        }
    }
}

pub(super) fn is_operator(name: &str) -> bool {
    matches!(
        name,
        "+" | "-"
            | "*"
            | "/"
            | "%"
            | "**"
            | "<"
            | "<="
            | ">"
            | ">="
            | "=="
            | "!="
            | "!"
            | "&&"
            | "||"
    )
}

/// The error for an expression GLSL has no counterpart of.
fn untranslatable(e: &Expr) -> TranslateError {
    match e {
        Expr::MethodCall(call, pos) => err(
            *pos,
            format!("`.{}()` can't be translated to GLSL", call.name),
        ),
        Expr::StringConstant(_, pos)
        | Expr::InterpolatedString(_, pos)
        | Expr::CharConstant(_, pos) => err(*pos, "strings can't be translated to GLSL"),
        Expr::Array(_, pos) => err(*pos, "arrays can't be translated to GLSL"),
        Expr::Map(_, pos) => err(*pos, "object maps can't be translated to GLSL"),
        Expr::Index(_, _, pos) => err(*pos, "indexing can't be translated to GLSL"),
        Expr::Dot(bin, _, pos) => match &bin.rhs {
            Expr::MethodCall(call, _) => {
                let target = match &bin.lhs {
                    Expr::Variable(v, _, _) => v.1.to_string(),
                    _ => "…".to_string(),
                };
                err(
                    *pos,
                    format!("`{target}.{}()` can't be translated to GLSL", call.name),
                )
            }
            _ => err(*pos, "properties can't be translated to GLSL"),
        },
        Expr::Property(_, pos) => err(*pos, "properties can't be translated to GLSL"),
        Expr::Unit(pos) => err(*pos, "`()` has no value in GLSL"),
        other => err(
            other.position(),
            "this expression can't be translated to GLSL",
        ),
    }
}
