//! Rhai → GLSL: translates a script function of (x, y) into a GLSL function by walking the
//! Rhai AST (the `internals` feature). Everything is float; comparisons and logic are bool.
//!
//! Supported: float arithmetic (integer literals and loop counters become floats), unary
//! minus, comparisons, `&&` `||` `!`, if/else as statement and as expression, `let`,
//! assignment and compound assignment, the math built-ins of [`BUILTINS`], `PI`, `E`, `time`,
//! the script's params by name, calls to other script functions (no recursion), and `for`
//! loops over constant integer ranges. Anything else is an error at its line:col, never a
//! wrong shader.

use crate::uniforms;
use rhai::{ASTNode, Expr, Position, Stmt, AST};
use std::collections::{BTreeMap, HashMap, HashSet};

/// Rhai built-in → (GLSL spelling, arity). `log` is base 10 in Rhai, natural in GLSL.
pub const BUILTINS: &[(&str, &str, usize)] = &[
    ("sin", "sin", 1),
    ("cos", "cos", 1),
    ("tan", "tan", 1),
    ("asin", "relief_asin", 1),
    ("acos", "relief_acos", 1),
    ("atan", "atan", 1),
    ("atan", "atan", 2),
    ("atan2", "atan", 2),
    ("sinh", "sinh", 1),
    ("cosh", "cosh", 1),
    ("tanh", "tanh", 1),
    ("exp", "exp", 1),
    ("ln", "log", 1),
    ("log", "relief_log10", 1),
    ("sqrt", "sqrt", 1),
    ("abs", "abs", 1),
    ("sign", "sign", 1),
    ("floor", "floor", 1),
    ("ceil", "ceil", 1),
    ("fract", "fract", 1),
    ("min", "min", 2),
    ("max", "max", 2),
    ("clamp", "clamp", 3),
    ("mix", "mix", 3),
    ("step", "step", 2),
    ("smoothstep", "smoothstep", 3),
    ("pow", "pow", 2),
];

/// How deep calls between script functions may nest, as the engine allows them on the CPU
/// (`set_max_call_levels` in [`crate::script::engine`]). The translator recurses once per
/// level, so a longer chain of helpers must be an error, not a stack overflow.
pub const MAX_CALL_DEPTH: usize = 32;

/// How many times nested `for` loops may run in all, loops in called helpers included. GLSL
/// compilers unroll short loops: 18 nested `for i in 0..2` took llvmpipe minutes to compile
/// (each level doubles it; 12 levels, 4096 runs, take 0.3 s), freezing relief on the save.
pub const MAX_LOOP_RUNS: u64 = 4096;

/// How much GLSL a surface may become once every call is inlined (bytes of function bodies,
/// each call counting its callee's whole inlined size). Drivers inline every call: helpers
/// that each call the next twice double the code per level, and 13 levels took llvmpipe
/// 13 s to compile (14 levels over 100 s), freezing relief on the save. Real surfaces stay
/// far below (the whole 41-surface test corpus is 11 KB of GLSL); 8 doubling levels, just
/// under the limit, compile in about 0.7 s.
pub const MAX_INLINED_BYTES: u64 = 32 * 1024;

/// A translation error at a script position.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{line}:{col}: {message}")]
pub struct TranslateError {
    pub line: usize,
    pub col: usize,
    pub message: String,
}

fn err(pos: Position, message: impl Into<String>) -> TranslateError {
    TranslateError {
        line: pos.line().unwrap_or(0),
        col: pos.position().unwrap_or(0),
        message: message.into(),
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ty {
    Float,
    Bool,
}

impl Ty {
    fn glsl(self) -> &'static str {
        match self {
            Ty::Float => "float",
            Ty::Bool => "bool",
        }
    }
}

/// The GLSL name of a script identifier (prefixed, so no GLSL keyword or built-in clashes).
pub fn local_name(name: &str) -> String {
    format!("r_{name}")
}

/// The GLSL function generated for script function `name` with `arity` arguments.
/// Closures get generated names such as `anon$e224…`; GLSL identifiers take only
/// letters, digits and underscores.
pub fn function_name(prefix: &str, name: &str, arity: usize) -> String {
    let clean: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("rf{prefix}_{clean}_{arity}")
}

/// Literal spelling of a float that GLSL reads back exactly.
pub fn float_literal(v: f64) -> String {
    let v = v as f32;
    if v.is_finite() && v == v.trunc() && v.abs() < 1e7 {
        format!("{v:.1}")
    } else {
        format!("{v:e}")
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

fn params_of(ast: &AST, name: &str, arity: usize) -> Option<Vec<String>> {
    ast.iter_functions()
        .find(|f| f.name == name && f.params.len() == arity)
        .map(|f| f.params.iter().map(|p| p.to_string()).collect())
}

/// Translates script functions into GLSL, following calls between them.
pub struct Translator<'a> {
    ast: &'a AST,
    /// Keeps the functions of different scripts apart in one shader.
    prefix: String,
    params: HashSet<String>,
    /// Finished functions, by GLSL name, in dependency order of completion.
    done: BTreeMap<String, (usize, String)>,
    order: usize,
    /// Functions being translated (for recursion detection).
    stack: Vec<String>,
    /// How many times the loops of each finished function run, nested ones multiplied.
    loop_runs: HashMap<String, u64>,
    /// The size of each finished function with every call inlined.
    inlined: HashMap<String, u64>,
}

struct Body {
    out: String,
    indent: usize,
    /// Variables in scope, with their types (a stack of scopes).
    scopes: Vec<Vec<(String, Ty)>>,
    temps: usize,
    /// Runs of the loops around the current statement (1 outside any), and the most so far.
    loop_scale: u64,
    loop_runs: u64,
    /// The inlined size of the functions this body calls, one count per call site.
    callees: u64,
}

impl Body {
    fn line(&mut self, text: &str) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn lookup(&self, name: &str) -> Option<Ty> {
        self.scopes
            .iter()
            .rev()
            .find_map(|s| s.iter().rev().find(|(n, _)| n == name).map(|(_, t)| *t))
    }

    fn declare(&mut self, name: &str, ty: Ty) {
        if let Some(scope) = self.scopes.last_mut() {
            scope.push((name.to_string(), ty));
        }
    }

    fn temp(&mut self) -> String {
        self.temps += 1;
        format!("r_tmp{}", self.temps)
    }
}

impl<'a> Translator<'a> {
    pub fn new(
        ast: &'a AST,
        prefix: &str,
        params: impl IntoIterator<Item = String>,
    ) -> Translator<'a> {
        Translator {
            ast,
            prefix: prefix.to_string(),
            params: params.into_iter().collect(),
            done: BTreeMap::new(),
            order: 0,
            stack: Vec::new(),
            loop_runs: HashMap::new(),
            inlined: HashMap::new(),
        }
    }

    /// The size of finished function `glsl` with every call inlined (0 if unknown).
    pub fn inlined_bytes(&self, glsl: &str) -> u64 {
        self.inlined.get(glsl).copied().unwrap_or(0)
    }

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

    /// All translated functions, callees before callers.
    pub fn source(&self) -> String {
        let mut fns: Vec<&(usize, String)> = self.done.values().collect();
        fns.sort_by_key(|(o, _)| *o);
        fns.iter()
            .map(|(_, t)| t.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Translates a block; with `value`, its last statement is the function's result.
    fn block(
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
    fn if_value(&mut self, b: &mut Body, stmt: &Stmt, target: &str) -> Result<(), TranslateError> {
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

    fn branch_value(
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

    fn stmt(&mut self, b: &mut Body, s: &Stmt) -> Result<(), TranslateError> {
        match s {
            Stmt::Noop(_) => Ok(()),
            Stmt::Var(x, _, pos) => {
                let (ident, init, _) = &**x;
                let name = ident.name.to_string();
                let (v, ty) = self.expr(b, init)?;
                if b.scopes
                    .last()
                    .is_some_and(|s| s.iter().any(|(n, _)| *n == name))
                {
                    return Err(err(
                        *pos,
                        format!(
                            "`{name}` is declared twice in one block (GLSL can't shadow there)"
                        ),
                    ));
                }
                b.line(&format!("{} {} = {v};", ty.glsl(), local_name(&name)));
                b.declare(&name, ty);
                Ok(())
            }
            Stmt::Assignment(x) => {
                let (op, bin) = &**x;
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
                match op.get_op_assignment_info() {
                    None => {
                        if rty != ty {
                            return Err(err(
                                bin.rhs.position(),
                                format!("`{name}` holds a {}, not a {}", ty.glsl(), rty.glsl()),
                            ));
                        }
                        b.line(&format!("{target} = {rhs};"));
                    }
                    Some((_, _, _, _, _, op_syntax)) => {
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
                    }
                }
                Ok(())
            }
            Stmt::If(flow, _) => {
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
            Stmt::For(x, pos) => {
                let (var, counter, flow) = &**x;
                if counter.is_some() {
                    return Err(err(
                        *pos,
                        "`for (x, i) in ...` can't be translated to GLSL; use one loop variable",
                    ));
                }
                let (lo, hi, inclusive) = const_range(&flow.expr)?;
                let trips = (hi - lo + inclusive as i64).max(1) as u64;
                let outer = b.loop_scale;
                b.loop_scale = nested_runs(outer, trips, *pos)?;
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
            Stmt::While(_, pos) | Stmt::Do(_, _, pos) => Err(err(
                *pos,
                "`while`/`do`/`loop` can't be translated to GLSL; use `for i in 0..N`",
            )),
            Stmt::BreakLoop(_, _, pos) => {
                Err(err(*pos, "`break`/`continue` can't be translated to GLSL"))
            }
            Stmt::Switch(_, pos) => Err(err(
                *pos,
                "`switch` can't be translated to GLSL; use if/else",
            )),
            Stmt::TryCatch(_, pos) => Err(err(*pos, "`try`/`catch` can't be translated to GLSL")),
            other => Err(err(
                other.position(),
                "this statement can't be translated to GLSL",
            )),
        }
    }

    fn nested(&mut self, b: &mut Body, stmts: &[Stmt]) -> Result<(), TranslateError> {
        b.indent += 1;
        b.scopes.push(Vec::new());
        for s in stmts {
            self.stmt(b, s)?;
        }
        b.scopes.pop();
        b.indent -= 1;
        Ok(())
    }

    fn float_expr(&mut self, b: &mut Body, e: &Expr) -> Result<String, TranslateError> {
        match self.expr(b, e)? {
            (v, Ty::Float) => Ok(v),
            (_, Ty::Bool) => Err(err(
                e.position(),
                "expected a number, found a true/false value",
            )),
        }
    }

    fn bool_expr(&mut self, b: &mut Body, e: &Expr) -> Result<String, TranslateError> {
        match self.expr(b, e)? {
            (v, Ty::Bool) => Ok(v),
            (_, Ty::Float) => Err(err(
                e.position(),
                "expected a condition (a comparison), found a number",
            )),
        }
    }

    fn expr(&mut self, b: &mut Body, e: &Expr) -> Result<(String, Ty), TranslateError> {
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
            Expr::Variable(v, _, pos) => {
                let name = v.1.as_str();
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
                    _ => Err(err(*pos, format!("unknown variable `{name}`"))),
                }
            }
            Expr::And(list, _) | Expr::Or(list, _) => {
                let op = if matches!(e, Expr::And(..)) {
                    "&&"
                } else {
                    "||"
                };
                let parts = list
                    .iter()
                    .map(|x| self.bool_expr(b, x))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok((format!("({})", parts.join(&format!(" {op} "))), Ty::Bool))
            }
            Expr::Stmt(block) => {
                // An `if` used as a value (or a block with a final value): hoist into a temp.
                match block.statements() {
                    [s @ Stmt::If(..)] => {
                        let t = b.temp();
                        b.line(&format!("float {t};"));
                        self.if_value(b, s, &t)?;
                        Ok((t, Ty::Float))
                    }
                    _ => Err(err(
                        e.position(),
                        "this block can't be used as a value in GLSL",
                    )),
                }
            }
            Expr::FnCall(call, pos) => self.call(b, call, *pos),
            Expr::MethodCall(call, pos) => Err(err(
                *pos,
                format!("`.{}()` can't be translated to GLSL", call.name),
            )),
            Expr::StringConstant(_, pos)
            | Expr::InterpolatedString(_, pos)
            | Expr::CharConstant(_, pos) => Err(err(*pos, "strings can't be translated to GLSL")),
            Expr::Array(_, pos) => Err(err(*pos, "arrays can't be translated to GLSL")),
            Expr::Map(_, pos) => Err(err(*pos, "object maps can't be translated to GLSL")),
            Expr::Index(_, _, pos) => Err(err(*pos, "indexing can't be translated to GLSL")),
            Expr::Dot(bin, _, pos) => match &bin.rhs {
                Expr::MethodCall(call, _) => {
                    let target = match &bin.lhs {
                        Expr::Variable(v, _, _) => v.1.to_string(),
                        _ => "…".to_string(),
                    };
                    Err(err(
                        *pos,
                        format!("`{target}.{}()` can't be translated to GLSL", call.name),
                    ))
                }
                _ => Err(err(*pos, "properties can't be translated to GLSL")),
            },
            Expr::Property(_, pos) => Err(err(*pos, "properties can't be translated to GLSL")),
            Expr::Unit(pos) => Err(err(*pos, "`()` has no value in GLSL")),
            other => Err(err(
                other.position(),
                "this expression can't be translated to GLSL",
            )),
        }
    }

    fn call(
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

    fn operator(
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

/// `runs` runs of loops inside loops that run `scale` times, within [`MAX_LOOP_RUNS`].
fn nested_runs(scale: u64, runs: u64, at: Position) -> Result<u64, TranslateError> {
    match scale.checked_mul(runs) {
        Some(total) if total <= MAX_LOOP_RUNS => Ok(total),
        _ => Err(err(
            at,
            format!("nested `for` loops in GLSL may run at most {MAX_LOOP_RUNS} times in all"),
        )),
    }
}

fn is_operator(name: &str) -> bool {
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

/// GLSL helpers the generated code may call.
/// llvmpipe's asin/acos are approximations good to ~2e-4; these go through atan, which it
/// computes to float precision.
pub const PRELUDE: &str = "float relief_log10(float v) { return log(v) * 0.4342944819032518; }\n\
float relief_asin(float v) { return atan(v, sqrt(max(1.0 - v * v, 0.0))); }\n\
float relief_acos(float v) { return atan(sqrt(max(1.0 - v * v, 0.0)), v); }\n\
float relief_mod(float a, float b) { return a - b * trunc(a / b); }\n";

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of `n` helpers, each calling the next.
    fn chain(n: usize) -> String {
        let mut src: String = (0..n)
            .map(|i| format!("fn f{i}(x, y) {{ f{}(y, x) + 1.0 }}\n", i + 1))
            .collect();
        src.push_str(&format!("fn f{n}(x, y) {{ x * y }}\n"));
        src
    }

    fn loop_error(range: &str) -> TranslateError {
        let src = format!(
            "fn f(x, y) {{\n    let s = 0.0;\n    for i in {range} {{ s += x; }}\n    s\n}}"
        );
        let ast = crate::script::engine(Default::default())
            .compile(src)
            .unwrap();
        Translator::new(&ast, "", [])
            .function("f", 2, Position::NONE)
            .unwrap_err()
    }

    #[test]
    fn extreme_loop_bounds_are_an_error_not_an_overflow() {
        // Found by tests/fuzz.rs: `hi - lo` overflowed (a panic in debug builds; in release
        // it wrapped, and this loop passed the 4096 check).
        for range in [
            "-9223372036854775807..1",
            "-9223372036854775807..9223372036854775807",
            "-1..9223372036854775807",
        ] {
            let e = loop_error(range);
            assert_eq!(e.line, 3, "{range}: {e}");
            assert!(
                e.message.contains("at most 4096 times") || e.message.contains("32-bit"),
                "{range}: {e}"
            );
        }
        // Found by tests/fuzz.rs too: GLSL ints are 32-bit, and f32 stops near 3.4e38.
        let e = loop_error("5000000000..5000000004");
        assert!(e.message.contains("must fit a 32-bit GLSL int"), "{e}");
        let e =
            crate::script::Script::load("t.rhai", "surface(\"s\", |x, y| x * 1e308);").unwrap_err();
        assert!(e.message.contains("beyond what a GLSL float holds"), "{e}");
    }

    #[test]
    fn exponential_inlining_is_an_error_and_real_surfaces_are_far_below() {
        // Each helper calls the next twice: 2^n copies once a driver inlines them.
        let chain = |levels: usize| {
            let mut src = String::from("fn f0(x, y) { sin(x) * cos(y) + x * y }\n");
            for i in 1..=levels {
                src.push_str(&format!(
                    "fn f{i}(x, y) {{ f{p}(y, x) + f{p}(x, y) }}\n",
                    p = i - 1
                ));
            }
            src.push_str(&format!("surface(\"s\", f{levels});\n"));
            src
        };
        assert!(crate::script::Script::load("t.rhai", &chain(6)).is_ok());
        let e = crate::script::Script::load("t.rhai", &chain(14)).unwrap_err();
        assert!(e.message.contains("KB of GLSL"), "{e}");
        assert!(e.line >= 1, "{e}");
        for (file, src) in [
            ("surfaces.rhai", include_str!("../../scripts/surfaces.rhai")),
            (
                "corpus.rhai",
                include_str!("../../tests/scripts/corpus.rhai"),
            ),
        ] {
            let s = crate::script::Script::load(file, src).unwrap_or_else(|e| panic!("{e}"));
            assert!(!s.surfaces.is_empty());
        }
    }

    #[test]
    fn nested_loops_are_bounded_in_all_helpers_included() {
        // Found by tests/fuzz.rs: 18 nested `for i in 0..2` (in a closure) translated, each
        // loop being short, and then the driver, unrolling them, took minutes to compile.
        let nest = |depth: usize| {
            format!(
                "let s = 0.0; {} s += x; {} s",
                "for i in 0..4 { ".repeat(depth),
                "}".repeat(depth)
            )
        };
        let translate = |src: &str| {
            let ast = crate::script::engine(Default::default())
                .compile(src)
                .unwrap();
            Translator::new(&ast, "", []).function("f", 2, Position::NONE)
        };
        // 4^6 = 4096 runs in all is the most.
        assert!(translate(&format!("fn f(x, y) {{ {} }}", nest(6))).is_ok());
        let e = translate(&format!("fn f(x, y) {{\n{}\n}}", nest(7))).unwrap_err();
        assert!(e.message.contains("at most 4096 times in all"), "{e}");
        assert_eq!(e.line, 2, "{e}");
        // Through a helper: its loops run as many times as the loops around the call.
        let src = format!(
            "fn g(x, y) {{ {} }}\nfn f(x, y) {{\n    let s = 0.0;\n    for i in 0..8 {{ s += g(x, y); }}\n    s\n}}",
            nest(5)
        );
        let e = translate(&src).unwrap_err();
        assert!(e.message.contains("at most 4096 times in all"), "{e}");
        assert_eq!(e.line, 4, "{e}");
        // One loop of 4096 that calls a helper without loops is fine.
        let src = "fn g(x, y) { x * y }\nfn f(x, y) { let s = 0.0; for i in 0..4096 { s += g(x, i); } s }";
        assert!(translate(src).is_ok());
    }

    #[test]
    fn a_long_chain_of_calls_is_an_error_not_a_stack_overflow() {
        // Found by tests/fuzz.rs: the translator recursed once per call, so 200 helpers
        // overflowed a test thread's stack (an abort, not an error), and longer chains any.
        let ast = crate::script::engine(Default::default())
            .compile(chain(200))
            .unwrap();
        let e = Translator::new(&ast, "", [])
            .function("f0", 2, Position::new(7, 1))
            .unwrap_err();
        assert!(e.message.contains("nest deeper than 32"), "{e}");
        // The deepest chain the engine runs still translates.
        let ast = crate::script::engine(Default::default())
            .compile(chain(MAX_CALL_DEPTH - 1))
            .unwrap();
        let mut t = Translator::new(&ast, "", []);
        assert_eq!(t.function("f0", 2, Position::NONE).unwrap(), "rf_f0_2");
        assert!(t.source().contains("float rf_f31_2(float r_x, float r_y)"));
    }
}
