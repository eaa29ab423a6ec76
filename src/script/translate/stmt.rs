//! Statements: blocks, `let`, assignment, `if` as statement and as value, `for` over a
//! constant range, `return`; everything else is an error at its position.

use super::calls::nested_runs;
use super::glsl::{local_name, Body};
use super::{err, TranslateError, Translator, Ty};
use rhai::{BinaryExpr, Expr, FlowControl, Ident, OpAssignment, Position, Stmt};

impl<'a> Translator<'a> {
    /// Translates a block; with `value`, its last statement is the function's result.
    pub(super) fn block(
        &mut self,
        b: &mut Body,
        stmts: &[Stmt],
        value: bool,
        at: Position,
    ) -> Result<(), TranslateError> {
        let Some((last, init)) = stmts.split_last() else {
            if value {
                return Err(err(
                    at,
                    "the function returns nothing (its last expression must be a number)",
                ));
            }
            return Ok(());
        };
        for s in init {
            self.stmt(b, s)?;
        }
        if !value {
            return self.stmt(b, last);
        }
        match last {
            Stmt::Return(..) => self.stmt(b, last),
            Stmt::Expr(e) => {
                let v = self.float_expr(b, e)?;
                b.line(&format!("return {v};"));
                Ok(())
            }
            Stmt::FnCall(call, pos) => {
                let e = Expr::FnCall(call.clone(), *pos);
                let v = self.float_expr(b, &e)?;
                b.line(&format!("return {v};"));
                Ok(())
            }
            Stmt::If(..) => {
                let t = b.temp();
                b.line(&format!("float {t};"));
                self.if_value(b, last, &t)?;
                b.line(&format!("return {t};"));
                Ok(())
            }
            other => {
                self.stmt(b, other)?;
                Err(err(
                    other.position(),
                    "the function must end with the value it returns",
                ))
            }
        }
    }

    /// An `if` whose branches produce a value, stored into `target`.
    pub(super) fn if_value(
        &mut self,
        b: &mut Body,
        stmt: &Stmt,
        target: &str,
    ) -> Result<(), TranslateError> {
        let Stmt::If(flow, pos) = stmt else {
            return Err(err(stmt.position(), "expected an if"));
        };
        let c = self.bool_expr(b, &flow.expr)?;
        b.line(&format!("if ({c}) {{"));
        self.branch_value(b, flow.body.statements(), target, *pos)?;
        b.line("} else {");
        if flow.branch.statements().is_empty() {
            return Err(err(*pos, "an `if` used as a value needs an `else`"));
        }
        self.branch_value(b, flow.branch.statements(), target, *pos)?;
        b.line("}");
        Ok(())
    }

    pub(super) fn branch_value(
        &mut self,
        b: &mut Body,
        stmts: &[Stmt],
        target: &str,
        at: Position,
    ) -> Result<(), TranslateError> {
        b.indent += 1;
        b.scopes.push(Vec::new());
        let Some((last, init)) = stmts.split_last() else {
            return Err(err(at, "an empty branch has no value"));
        };
        for s in init {
            self.stmt(b, s)?;
        }
        match last {
            Stmt::Expr(e) => {
                let v = self.float_expr(b, e)?;
                b.line(&format!("{target} = {v};"));
            }
            Stmt::FnCall(call, pos) => {
                let v = self.float_expr(b, &Expr::FnCall(call.clone(), *pos))?;
                b.line(&format!("{target} = {v};"));
            }
            Stmt::If(..) => self.if_value(b, last, target)?,
            Stmt::Return(..) => self.stmt(b, last)?,
            other => return Err(err(other.position(), "this branch must end with a value")),
        }
        b.scopes.pop();
        b.indent -= 1;
        Ok(())
    }

    /// One statement: each kind GLSL has goes to its own function; the rest are errors.
    pub(super) fn stmt(&mut self, b: &mut Body, s: &Stmt) -> Result<(), TranslateError> {
        match s {
            Stmt::Noop(_) => Ok(()),
            Stmt::Var(x, _, pos) => {
                let (ident, init, _) = &**x;
                self.let_stmt(b, &ident.name, init, *pos)
            }
            Stmt::Assignment(x) => {
                let (op, bin) = &**x;
                self.assign_stmt(b, op, bin)
            }
            Stmt::If(flow, _) => self.if_stmt(b, flow),
            Stmt::For(x, pos) => self.for_stmt(b, x, *pos),
            Stmt::Block(block) => {
                b.line("{");
                self.nested(b, block.statements())?;
                b.line("}");
                Ok(())
            }
            Stmt::Return(Some(e), _, _) => {
                let v = self.float_expr(b, e)?;
                b.line(&format!("return {v};"));
                Ok(())
            }
            Stmt::Return(None, _, pos) => Err(err(*pos, "`return` needs a value here")),
            Stmt::Expr(e) => {
                // A lone expression statement has no effect in GLSL; translate it to check it.
                let _ = self.expr(b, e)?;
                Ok(())
            }
            Stmt::FnCall(call, pos) => {
                let _ = self.expr(b, &Expr::FnCall(call.clone(), *pos))?;
                Ok(())
            }
            other => Err(untranslatable(other)),
        }
    }

    /// `let name = init;`, refused when the block already declares `name`.
    fn let_stmt(
        &mut self,
        b: &mut Body,
        name: &str,
        init: &Expr,
        pos: Position,
    ) -> Result<(), TranslateError> {
        let name = name.to_string();
        let (v, ty) = self.expr(b, init)?;
        if b.scopes
            .last()
            .is_some_and(|s| s.iter().any(|(n, _)| *n == name))
        {
            return Err(err(
                pos,
                format!("`{name}` is declared twice in one block (GLSL can't shadow there)"),
            ));
        }
        b.line(&format!("{} {} = {v};", ty.glsl(), local_name(&name)));
        b.declare(&name, ty);
        Ok(())
    }

    /// `x = e` or `x op= e` on a local variable of the same type.
    fn assign_stmt(
        &mut self,
        b: &mut Body,
        op: &OpAssignment,
        bin: &BinaryExpr,
    ) -> Result<(), TranslateError> {
        let Expr::Variable(v, _, pos) = &bin.lhs else {
            return Err(err(
                bin.lhs.position(),
                "only plain variables can be assigned to",
            ));
        };
        let name = v.1.to_string();
        let Some(ty) = b.lookup(&name) else {
            return Err(err(
                *pos,
                format!("`{name}` is not a local variable (params and time are read-only)"),
            ));
        };
        let (rhs, rty) = self.expr(b, &bin.rhs)?;
        let target = local_name(&name);
        let Some((_, _, _, _, _, op_syntax)) = op.get_op_assignment_info() else {
            if rty != ty {
                return Err(err(
                    bin.rhs.position(),
                    format!("`{name}` holds a {}, not a {}", ty.glsl(), rty.glsl()),
                ));
            }
            b.line(&format!("{target} = {rhs};"));
            return Ok(());
        };
        if ty != Ty::Float || rty != Ty::Float {
            return Err(err(
                op.position(),
                format!("`{op_syntax}=` works on numbers only"),
            ));
        }
        let e = match op_syntax {
            "+" | "-" | "*" | "/" => format!("{target} {op_syntax}= {rhs};"),
            "**" => format!("{target} = pow({target}, {rhs});"),
            "%" => format!("{target} = relief_mod({target}, {rhs});"),
            other => {
                return Err(err(
                    op.position(),
                    format!("`{other}=` can't be translated to GLSL"),
                ))
            }
        };
        b.line(&e);
        Ok(())
    }

    /// `if` as a statement: its branches produce no value.
    fn if_stmt(&mut self, b: &mut Body, flow: &FlowControl) -> Result<(), TranslateError> {
        let c = self.bool_expr(b, &flow.expr)?;
        b.line(&format!("if ({c}) {{"));
        self.nested(b, flow.body.statements())?;
        if !flow.branch.statements().is_empty() {
            b.line("} else {");
            self.nested(b, flow.branch.statements())?;
        }
        b.line("}");
        Ok(())
    }

    /// `for x in a..b` over a constant range, counted into the loop budget.
    fn for_stmt(
        &mut self,
        b: &mut Body,
        x: &(Ident, Option<Ident>, FlowControl),
        pos: Position,
    ) -> Result<(), TranslateError> {
        let (var, counter, flow) = x;
        if counter.is_some() {
            return Err(err(
                pos,
                "`for (x, i) in ...` can't be translated to GLSL; use one loop variable",
            ));
        }
        let (lo, hi, inclusive) = const_range(&flow.expr)?;
        let trips = (hi - lo + inclusive as i64).max(1) as u64;
        let outer = b.loop_scale;
        b.loop_scale = nested_runs(outer, trips, pos)?;
        b.loop_runs = b.loop_runs.max(b.loop_scale);
        let i = b.temp();
        let cmp = if inclusive { "<=" } else { "<" };
        b.line(&format!("for (int {i} = {lo}; {i} {cmp} {hi}; ++{i}) {{"));
        b.indent += 1;
        b.scopes.push(vec![(var.name.to_string(), Ty::Float)]);
        b.line(&format!("float {} = float({i});", local_name(&var.name)));
        for s in flow.body.statements() {
            self.stmt(b, s)?;
        }
        b.loop_scale = outer;
        b.scopes.pop();
        b.indent -= 1;
        b.line("}");
        Ok(())
    }

    pub(super) fn nested(&mut self, b: &mut Body, stmts: &[Stmt]) -> Result<(), TranslateError> {
        b.indent += 1;
        b.scopes.push(Vec::new());
        for s in stmts {
            self.stmt(b, s)?;
        }
        b.scopes.pop();
        b.indent -= 1;
        Ok(())
    }
}

/// The error for a statement GLSL has no counterpart of, naming what to write instead.
fn untranslatable(s: &Stmt) -> TranslateError {
    match s {
        Stmt::While(_, pos) | Stmt::Do(_, _, pos) => err(
            *pos,
            "`while`/`do`/`loop` can't be translated to GLSL; use `for i in 0..N`",
        ),
        Stmt::BreakLoop(_, _, pos) => err(*pos, "`break`/`continue` can't be translated to GLSL"),
        Stmt::Switch(_, pos) => err(*pos, "`switch` can't be translated to GLSL; use if/else"),
        Stmt::TryCatch(_, pos) => err(*pos, "`try`/`catch` can't be translated to GLSL"),
        other => err(
            other.position(),
            "this statement can't be translated to GLSL",
        ),
    }
}

/// `a..b` or `a..=b` with integer constants (a unary minus allowed).
fn const_range(e: &Expr) -> Result<(i64, i64, bool), TranslateError> {
    let not_const = || {
        err(
            e.position(),
            "a `for` loop needs a constant integer range such as 0..8",
        )
    };
    let Expr::FnCall(call, _) = e else {
        return Err(not_const());
    };
    let inclusive = match call.name.as_str() {
        ".." => false,
        "..=" => true,
        _ => return Err(not_const()),
    };
    let int = |x: &Expr| -> Option<i64> {
        match x {
            Expr::IntegerConstant(i, _) => Some(*i),
            Expr::FnCall(c, _) if c.name == "-" && c.args.len() == 1 => match &c.args[0] {
                Expr::IntegerConstant(i, _) => i.checked_neg(),
                _ => None,
            },
            _ => None,
        }
    };
    match (
        call.args.first().and_then(int),
        call.args.get(1).and_then(int),
    ) {
        (Some(lo), Some(hi)) if i32::try_from(lo).is_err() || i32::try_from(hi).is_err() => {
            Err(err(
                e.position(),
                format!("the loop bounds {lo}..{hi} must fit a 32-bit GLSL int"),
            ))
        }
        // Checked: the span of two extreme bounds does not fit an i64.
        (Some(lo), Some(hi)) if hi.checked_sub(lo).is_some_and(|d| d.unsigned_abs() <= 4096) => {
            Ok((lo, hi, inclusive))
        }
        (Some(_), Some(_)) => Err(err(
            e.position(),
            "a `for` loop in GLSL may run at most 4096 times",
        )),
        _ => Err(not_const()),
    }
}
