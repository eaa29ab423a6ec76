
using namespace System.Management.Automation
using namespace System.Management.Automation.Language

Register-ArgumentCompleter -Native -CommandName 'relief' -ScriptBlock {
    param($wordToComplete, $commandAst, $cursorPosition)

    $commandElements = $commandAst.CommandElements
    $command = @(
        'relief'
        for ($i = 1; $i -lt $commandElements.Count; $i++) {
            $element = $commandElements[$i]
            if ($element -isnot [StringConstantExpressionAst] -or
                $element.StringConstantType -ne [StringConstantType]::BareWord -or
                $element.Value.StartsWith('-') -or
                $element.Value -eq $wordToComplete) {
                break
        }
        $element.Value
    }) -join ';'

    $completions = @(switch ($command) {
        'relief' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('--keys', '--keys', [CompletionResultType]::ParameterName, 'Key presses applied in order, e.g. "f f g PAGEUP" (the window''s key names)')
            [CompletionResult]::new('--set', '--set', [CompletionResultType]::ParameterName, 'Set a scene property, e.g. --set z_scale=2 (repeatable)')
            [CompletionResult]::new('--time', '--time', [CompletionResultType]::ParameterName, 'Scene time in seconds (runs the animation when it is unpaused)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('-V', '-V ', [CompletionResultType]::ParameterName, 'Print version')
            [CompletionResult]::new('--version', '--version', [CompletionResultType]::ParameterName, 'Print version')
            [CompletionResult]::new('shot', 'shot', [CompletionResultType]::ParameterValue, 'Render one frame headless to a PNG (or, with --aov position|normal, a float32 EXR)')
            [CompletionResult]::new('record', 'record', [CompletionResultType]::ParameterValue, 'Render a script''s timeline headless, with a fixed timestep, to numbered PNGs in DIR or to a video (OUT.mp4, OUT.webm: needs ffmpeg)')
            [CompletionResult]::new('test', 'test', [CompletionResultType]::ParameterValue, 'Run test scripts headless: compare each screenshot(name) with golden/<script>/<name>.png beside the script and check every assert (exit 1 on failure)')
            [CompletionResult]::new('transpile', 'transpile', [CompletionResultType]::ParameterValue, 'Print the GLSL that relief generates from a script''s surfaces')
            [CompletionResult]::new('check', 'check', [CompletionResultType]::ParameterValue, 'Compile every shader program headless and print all diagnostics (exit 1 on errors)')
            [CompletionResult]::new('init', 'init', [CompletionResultType]::ParameterValue, 'Write the default shaders/, scripts/ and textures/ into DIR to edit')
            [CompletionResult]::new('lab', 'lab', [CompletionResultType]::ParameterValue, 'Labs as data: write a lab out as a folder, or prove a lab folder''s checks')
            [CompletionResult]::new('completions', 'completions', [CompletionResultType]::ParameterValue, 'Print the completions of relief''s verbs and options for a shell, e.g. `relief completions bash > ~/.local/share/bash-completion/completions/relief`')
            [CompletionResult]::new('man', 'man', [CompletionResultType]::ParameterValue, 'Print relief''s man page (roff), e.g. `relief man > relief.1`')
            [CompletionResult]::new('help', 'help', [CompletionResultType]::ParameterValue, 'Print this message or the help of the given subcommand(s)')
            break
        }
        'relief;shot' {
            [CompletionResult]::new('-o', '-o', [CompletionResultType]::ParameterName, 'Where to write the image')
            [CompletionResult]::new('--output', '--output', [CompletionResultType]::ParameterName, 'Where to write the image')
            [CompletionResult]::new('--size', '--size', [CompletionResultType]::ParameterName, 'Image size in pixels')
            [CompletionResult]::new('--aov', '--aov', [CompletionResultType]::ParameterName, 'What to write: the lit colour image, or world position/normal per pixel')
            [CompletionResult]::new('--view', '--view', [CompletionResultType]::ParameterName, 'Which of key r''s views to draw (the same as --set compare=VIEW)')
            [CompletionResult]::new('--step', '--step', [CompletionResultType]::ParameterName, 'The frame where the timeline''s step N (from 1) or TITLE begins, instead of --time')
            [CompletionResult]::new('--keys', '--keys', [CompletionResultType]::ParameterName, 'Key presses applied in order, e.g. "f f g PAGEUP" (the window''s key names)')
            [CompletionResult]::new('--set', '--set', [CompletionResultType]::ParameterName, 'Set a scene property, e.g. --set z_scale=2 (repeatable)')
            [CompletionResult]::new('--time', '--time', [CompletionResultType]::ParameterName, 'Scene time in seconds (runs the animation when it is unpaused)')
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('--print-state', '--print-state', [CompletionResultType]::ParameterName, 'Print the scene state (name=value lines) after the keys and sets')
            [CompletionResult]::new('--stats', '--stats', [CompletionResultType]::ParameterName, 'Print the frame''s GPU counters: primitives=, gpu_surface_ms=, gpu_deco_ms=, gpu_frame_ms= (renders even without -o)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help (see more with ''--help'')')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help (see more with ''--help'')')
            break
        }
        'relief;record' {
            [CompletionResult]::new('-o', '-o', [CompletionResultType]::ParameterName, 'A folder for frame_00000.png, ... or a video file (.mp4, .webm, .mkv, .mov, .gif)')
            [CompletionResult]::new('--output', '--output', [CompletionResultType]::ParameterName, 'A folder for frame_00000.png, ... or a video file (.mp4, .webm, .mkv, .mov, .gif)')
            [CompletionResult]::new('--fps', '--fps', [CompletionResultType]::ParameterName, 'Frames per second')
            [CompletionResult]::new('--duration', '--duration', [CompletionResultType]::ParameterName, 'Seconds to record (default: until the timeline ends)')
            [CompletionResult]::new('--size', '--size', [CompletionResultType]::ParameterName, 'Frame size in pixels (default: the script''s size(), else 900x600)')
            [CompletionResult]::new('--keys', '--keys', [CompletionResultType]::ParameterName, 'Key presses applied in order, e.g. "f f g PAGEUP" (the window''s key names)')
            [CompletionResult]::new('--set', '--set', [CompletionResultType]::ParameterName, 'Set a scene property, e.g. --set z_scale=2 (repeatable)')
            [CompletionResult]::new('--time', '--time', [CompletionResultType]::ParameterName, 'Scene time in seconds (runs the animation when it is unpaused)')
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;test' {
            [CompletionResult]::new('--junit', '--junit', [CompletionResultType]::ParameterName, 'Also write the results as JUnit XML to FILE')
            [CompletionResult]::new('--shard', '--shard', [CompletionResultType]::ParameterName, 'Run the K-th of N disjoint slices of the scripts, ordered by path (a CI matrix)')
            [CompletionResult]::new('--report', '--report', [CompletionResultType]::ParameterName, 'Also write a self-contained HTML report (index.html and its images) into DIR')
            [CompletionResult]::new('--grades', '--grades', [CompletionResultType]::ParameterName, 'Also write the points per workspace and requirement: FILE.csv (a gradebook''s import) or FILE.json (Gradescope''s results.json, one per workspace); repeatable')
            [CompletionResult]::new('--timeout', '--timeout', [CompletionResultType]::ParameterName, 'Fail a script still running after S seconds (default 120). Given, or with several --root, each workspace runs in child processes')
            [CompletionResult]::new('--memory', '--memory', [CompletionResultType]::ParameterName, 'Kill a workspace''s child over MB megabytes resident (default 2048; Linux, macOS)')
            [CompletionResult]::new('--jobs', '--jobs', [CompletionResultType]::ParameterName, 'Isolated workspaces run N side by side (default 2, or 1 on a one-core machine)')
            [CompletionResult]::new('--out-dir', '--out-dir', [CompletionResultType]::ParameterName, 'Where failure images go (a grading run''s child)')
            [CompletionResult]::new('--lab', '--lab', [CompletionResultType]::ParameterName, 'Grade with this lab''s reference (a built-in lab''s name or a lab folder), each requirement on its own code; default: the lab each workspace''s lab.toml names')
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('--bless', '--bless', [CompletionResultType]::ParameterName, 'Write the goldens (new or differing) instead of failing')
            [CompletionResult]::new('--child', '--child', [CompletionResultType]::ParameterName, 'A grading run''s child: steps as JSON lines on stdout')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;transpile' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;check' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;init' {
            [CompletionResult]::new('--lab', '--lab', [CompletionResultType]::ParameterName, 'A student''s starter instead of the finished lab: the parts the lab asks for are cut out, each left as a stub that compiles between `// TODO E3: …` and `// END E3`. A built-in lab (tp6, tess) or a lab folder')
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;lab' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('export', 'export', [CompletionResultType]::ParameterValue, 'Write a lab (a built-in one''s name, or a folder) as a lab folder: lab.toml, reference/, checks/; mark your own reference in it')
            [CompletionResult]::new('check', 'check', [CompletionResultType]::ParameterValue, 'Prove a lab: its marks and checks agree, the reference earns full marks, the starter loses exactly the parts it cuts, and each part''s mutants are killed by its own checks')
            [CompletionResult]::new('help', 'help', [CompletionResultType]::ParameterValue, 'Print this message or the help of the given subcommand(s)')
            break
        }
        'relief;lab;export' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;lab;check' {
            [CompletionResult]::new('--max-mutants', '--max-mutants', [CompletionResultType]::ParameterName, 'At most N mutants of each marked part, spread over the kinds of mutation')
            [CompletionResult]::new('--jobs', '--jobs', [CompletionResultType]::ParameterName, 'Mutants graded N side by side, each in a child process (default 2, or 1 on a one-core machine)')
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('--json', '--json', [CompletionResultType]::ParameterName, 'Print the result as JSON (for CI) instead of the table')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;lab;help' {
            [CompletionResult]::new('export', 'export', [CompletionResultType]::ParameterValue, 'Write a lab (a built-in one''s name, or a folder) as a lab folder: lab.toml, reference/, checks/; mark your own reference in it')
            [CompletionResult]::new('check', 'check', [CompletionResultType]::ParameterValue, 'Prove a lab: its marks and checks agree, the reference earns full marks, the starter loses exactly the parts it cuts, and each part''s mutants are killed by its own checks')
            [CompletionResult]::new('help', 'help', [CompletionResultType]::ParameterValue, 'Print this message or the help of the given subcommand(s)')
            break
        }
        'relief;lab;help;export' {
            break
        }
        'relief;lab;help;check' {
            break
        }
        'relief;lab;help;help' {
            break
        }
        'relief;completions' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;man' {
            [CompletionResult]::new('--root', '--root', [CompletionResultType]::ParameterName, 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)')
            [CompletionResult]::new('-h', '-h', [CompletionResultType]::ParameterName, 'Print help')
            [CompletionResult]::new('--help', '--help', [CompletionResultType]::ParameterName, 'Print help')
            break
        }
        'relief;help' {
            [CompletionResult]::new('shot', 'shot', [CompletionResultType]::ParameterValue, 'Render one frame headless to a PNG (or, with --aov position|normal, a float32 EXR)')
            [CompletionResult]::new('record', 'record', [CompletionResultType]::ParameterValue, 'Render a script''s timeline headless, with a fixed timestep, to numbered PNGs in DIR or to a video (OUT.mp4, OUT.webm: needs ffmpeg)')
            [CompletionResult]::new('test', 'test', [CompletionResultType]::ParameterValue, 'Run test scripts headless: compare each screenshot(name) with golden/<script>/<name>.png beside the script and check every assert (exit 1 on failure)')
            [CompletionResult]::new('transpile', 'transpile', [CompletionResultType]::ParameterValue, 'Print the GLSL that relief generates from a script''s surfaces')
            [CompletionResult]::new('check', 'check', [CompletionResultType]::ParameterValue, 'Compile every shader program headless and print all diagnostics (exit 1 on errors)')
            [CompletionResult]::new('init', 'init', [CompletionResultType]::ParameterValue, 'Write the default shaders/, scripts/ and textures/ into DIR to edit')
            [CompletionResult]::new('lab', 'lab', [CompletionResultType]::ParameterValue, 'Labs as data: write a lab out as a folder, or prove a lab folder''s checks')
            [CompletionResult]::new('completions', 'completions', [CompletionResultType]::ParameterValue, 'Print the completions of relief''s verbs and options for a shell, e.g. `relief completions bash > ~/.local/share/bash-completion/completions/relief`')
            [CompletionResult]::new('man', 'man', [CompletionResultType]::ParameterValue, 'Print relief''s man page (roff), e.g. `relief man > relief.1`')
            [CompletionResult]::new('help', 'help', [CompletionResultType]::ParameterValue, 'Print this message or the help of the given subcommand(s)')
            break
        }
        'relief;help;shot' {
            break
        }
        'relief;help;record' {
            break
        }
        'relief;help;test' {
            break
        }
        'relief;help;transpile' {
            break
        }
        'relief;help;check' {
            break
        }
        'relief;help;init' {
            break
        }
        'relief;help;lab' {
            [CompletionResult]::new('export', 'export', [CompletionResultType]::ParameterValue, 'Write a lab (a built-in one''s name, or a folder) as a lab folder: lab.toml, reference/, checks/; mark your own reference in it')
            [CompletionResult]::new('check', 'check', [CompletionResultType]::ParameterValue, 'Prove a lab: its marks and checks agree, the reference earns full marks, the starter loses exactly the parts it cuts, and each part''s mutants are killed by its own checks')
            break
        }
        'relief;help;lab;export' {
            break
        }
        'relief;help;lab;check' {
            break
        }
        'relief;help;completions' {
            break
        }
        'relief;help;man' {
            break
        }
        'relief;help;help' {
            break
        }
    })

    $completions.Where{ $_.CompletionText -like "$wordToComplete*" } |
        Sort-Object -Property ListItemText
}
