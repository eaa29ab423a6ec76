//! The call graph: a script function becomes a GLSL function, and so does every script
//! function it calls, within the limits on recursion, call depth, loop runs and inlined size.

use super::expr::is_operator;
use super::glsl::{function_name, local_name, Body, BUILTINS};
use super::{
    err, TranslateError, Translator, Ty, MAX_CALL_DEPTH, MAX_INLINED_BYTES, MAX_LOOP_RUNS,
};
use rhai::{ASTNode, Position, Stmt, AST};

impl<'a> Translator<'a> {
    /// Translates script function `name` (and what it calls); returns its GLSL name.
    pub fn function(
        &mut self,
        name: &str,
        arity: usize,
        at: Position,
    ) -> Result<String, TranslateError> {
        let glsl = function_name(&self.prefix, name, arity);
        if self.done.contains_key(&glsl) {
            return Ok(glsl);
        }
        if self.stack.contains(&glsl) {
            return Err(err(
                at,
                format!("`{name}` calls itself (recursion can't be translated to GLSL)"),
            ));
        }
        if self.stack.len() >= MAX_CALL_DEPTH {
            return Err(err(
                at,
                format!("calls to `{name}` nest deeper than {MAX_CALL_DEPTH} functions"),
            ));
        }
        let params = params_of(self.ast, name, arity).ok_or_else(|| {
            err(
                at,
                format!("no script function `{name}` with {arity} argument(s)"),
            )
        })?;
        self.stack.push(glsl.clone());
        let mut body = Body {
            out: String::new(),
            indent: 1,
            scopes: vec![params.iter().map(|p| (p.clone(), Ty::Float)).collect()],
            temps: 0,
            loop_scale: 1,
            loop_runs: 1,
            callees: 0,
        };
        let stmts = body_of(self.ast, name, arity);
        self.block(&mut body, &stmts, true, at)?;
        self.stack.pop();
        let args: Vec<String> = params
            .iter()
            .map(|p| format!("float {}", local_name(p)))
            .collect();
        let text = format!("float {glsl}({}) {{\n{}}}\n", args.join(", "), body.out);
        self.order += 1;
        self.done.insert(glsl.clone(), (self.order, text));
        self.loop_runs.insert(glsl.clone(), body.loop_runs);
        let inlined = (body.out.len() as u64).saturating_add(body.callees);
        if inlined > MAX_INLINED_BYTES {
            return Err(err(
                at,
                format!(
                    "`{name}` becomes {} KB of GLSL once its calls are inlined (at most {} KB): \
                     call helpers fewer times, or store a result in a `let` and reuse it",
                    inlined / 1024,
                    MAX_INLINED_BYTES / 1024
                ),
            ));
        }
        self.inlined.insert(glsl.clone(), inlined);
        Ok(glsl)
    }

    pub(super) fn call(
        &mut self,
        b: &mut Body,
        call: &rhai::FnCallExpr,
        pos: Position,
    ) -> Result<(String, Ty), TranslateError> {
        let name = call.name.as_str();
        let n = call.args.len();
        if call.op_token.is_some() || is_operator(name) {
            return self.operator(b, name, &call.args, pos);
        }
        if let Some((_, glsl, _)) = BUILTINS.iter().find(|(r, _, a)| *r == name && *a == n) {
            let args = call
                .args
                .iter()
                .map(|a| self.float_expr(b, a))
                .collect::<Result<Vec<_>, _>>()?;
            return Ok((format!("{glsl}({})", args.join(", ")), Ty::Float));
        }
        if params_of(self.ast, name, n).is_some() {
            let args = call
                .args
                .iter()
                .map(|a| self.float_expr(b, a))
                .collect::<Result<Vec<_>, _>>()?;
            let f = self.function(name, n, pos)?;
            let runs = self.loop_runs.get(&f).copied().unwrap_or(1);
            b.loop_runs = b.loop_runs.max(nested_runs(b.loop_scale, runs, pos)?);
            let size = self.inlined.get(&f).copied().unwrap_or(0);
            b.callees = b.callees.saturating_add(size);
            if b.callees > MAX_INLINED_BYTES {
                return Err(err(
                    pos,
                    format!(
                        "this call makes more than {} KB of GLSL once calls are inlined: \
                         call helpers fewer times, or store a result in a `let` and reuse it",
                        MAX_INLINED_BYTES / 1024
                    ),
                ));
            }
            return Ok((format!("{f}({})", args.join(", ")), Ty::Float));
        }
        if BUILTINS.iter().any(|(r, _, _)| *r == name) {
            return Err(err(
                pos,
                format!("`{name}` doesn't take {n} argument(s) in GLSL"),
            ));
        }
        Err(err(pos, format!("`{name}()` can't be translated to GLSL")))
    }
}

/// `runs` runs of loops inside loops that run `scale` times, within [`MAX_LOOP_RUNS`].
pub(super) fn nested_runs(scale: u64, runs: u64, at: Position) -> Result<u64, TranslateError> {
    match scale.checked_mul(runs) {
        Some(total) if total <= MAX_LOOP_RUNS => Ok(total),
        _ => Err(err(
            at,
            format!("nested `for` loops in GLSL may run at most {MAX_LOOP_RUNS} times in all"),
        )),
    }
}

/// The statements of one script function's body (via a per-function AST walk; rhai 1.27
/// does not export the body type itself).
fn body_of(ast: &AST, name: &str, arity: usize) -> Vec<Stmt> {
    let mut one = ast.clone_functions_only();
    one.retain_functions(|_, _, n, a| n == name && a == arity);
    let mut body = Vec::new();
    one.walk(&mut |path: &[ASTNode]| {
        if let [ASTNode::Stmt(stmt)] = path {
            body.push((*stmt).clone());
        }
        true
    });
    body
}

pub(super) fn params_of(ast: &AST, name: &str, arity: usize) -> Option<Vec<String>> {
    ast.iter_functions()
        .find(|f| f.name == name && f.params.len() == arity)
        .map(|f| f.params.iter().map(|p| p.to_string()).collect())
}
