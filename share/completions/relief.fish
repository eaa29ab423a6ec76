# Print an optspec for argparse to handle cmd's options that are independent of any subcommand.
function __fish_relief_global_optspecs
    string join \n root= keys= set= time= h/help V/version
end

function __fish_relief_needs_command
    # Figure out if the current invocation already has a command.
    set -l cmd (commandline -opc)
    set -e cmd[1]
    argparse -s (__fish_relief_global_optspecs) -- $cmd 2>/dev/null
    or return
    if set -q argv[1]
        # Also print the command, so this can be used to figure out what it is.
        echo $argv[1]
        return 1
    end
    return 0
end

function __fish_relief_using_subcommand
    set -l cmd (__fish_relief_needs_command)
    test -z "$cmd"
    and return 1
    contains -- $cmd[1] $argv
end

complete -c relief -n "__fish_relief_needs_command" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_needs_command" -l keys -d 'Key presses applied in order, e.g. "f f g PAGEUP" (the window\'s key names)' -r
complete -c relief -n "__fish_relief_needs_command" -l set -d 'Set a scene property, e.g. --set z_scale=2 (repeatable)' -r
complete -c relief -n "__fish_relief_needs_command" -l time -d 'Scene time in seconds (runs the animation when it is unpaused)' -r
complete -c relief -n "__fish_relief_needs_command" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_needs_command" -s V -l version -d 'Print version'
complete -c relief -n "__fish_relief_needs_command" -a "shot" -d 'Render one frame headless to a PNG (or, with --aov position|normal, a float32 EXR)'
complete -c relief -n "__fish_relief_needs_command" -a "record" -d 'Render a script\'s timeline headless, with a fixed timestep, to numbered PNGs in DIR or to a video (OUT.mp4, OUT.webm: needs ffmpeg)'
complete -c relief -n "__fish_relief_needs_command" -a "test" -d 'Run test scripts headless: compare each screenshot(name) with golden/<script>/<name>.png beside the script and check every assert (exit 1 on failure)'
complete -c relief -n "__fish_relief_needs_command" -a "transpile" -d 'Print the GLSL that relief generates from a script\'s surfaces'
complete -c relief -n "__fish_relief_needs_command" -a "check" -d 'Compile every shader program headless and print all diagnostics (exit 1 on errors)'
complete -c relief -n "__fish_relief_needs_command" -a "init" -d 'Write the default shaders/, scripts/ and textures/ into DIR to edit'
complete -c relief -n "__fish_relief_needs_command" -a "lab" -d 'Labs as data: write a lab out as a folder, or prove a lab folder\'s checks'
complete -c relief -n "__fish_relief_needs_command" -a "completions" -d 'Print the completions of relief\'s verbs and options for a shell, e.g. `relief completions bash > ~/.local/share/bash-completion/completions/relief`'
complete -c relief -n "__fish_relief_needs_command" -a "man" -d 'Print relief\'s man page (roff), e.g. `relief man > relief.1`'
complete -c relief -n "__fish_relief_needs_command" -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c relief -n "__fish_relief_using_subcommand shot" -s o -l output -d 'Where to write the image' -r -F
complete -c relief -n "__fish_relief_using_subcommand shot" -l size -d 'Image size in pixels' -r
complete -c relief -n "__fish_relief_using_subcommand shot" -l aov -d 'What to write: the lit colour image, or world position/normal per pixel' -r -f -a "color\t''
position\t'The displaced position as drawn (the tessellated, clipped geometry)'
normal\t'The evaluation stage\'s numerical normal as drawn'
surface-position\t'The exact surface\'s position at each pixel'
surface-normal\t'The exact surface\'s normal at each pixel'
texcoord\t'The texture coordinates at the drawn point (red u, green v)'"
complete -c relief -n "__fish_relief_using_subcommand shot" -l view -d 'Which of key r\'s views to draw (the same as --set compare=VIEW)' -r -f -a "yours\t'The workspace\'s shaders'
reference\t'The built-in reference solution, on the same scene'
difference\t'Yours against the reference: a heat image with its legend'"
complete -c relief -n "__fish_relief_using_subcommand shot" -l step -d 'The frame where the timeline\'s step N (from 1) or TITLE begins, instead of --time' -r
complete -c relief -n "__fish_relief_using_subcommand shot" -l keys -d 'Key presses applied in order, e.g. "f f g PAGEUP" (the window\'s key names)' -r
complete -c relief -n "__fish_relief_using_subcommand shot" -l set -d 'Set a scene property, e.g. --set z_scale=2 (repeatable)' -r
complete -c relief -n "__fish_relief_using_subcommand shot" -l time -d 'Scene time in seconds (runs the animation when it is unpaused)' -r
complete -c relief -n "__fish_relief_using_subcommand shot" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand shot" -l print-state -d 'Print the scene state (name=value lines) after the keys and sets'
complete -c relief -n "__fish_relief_using_subcommand shot" -l stats -d 'Print the frame\'s GPU counters: primitives=, gpu_surface_ms=, gpu_deco_ms=, gpu_frame_ms= (renders even without -o)'
complete -c relief -n "__fish_relief_using_subcommand shot" -s h -l help -d 'Print help (see more with \'--help\')'
complete -c relief -n "__fish_relief_using_subcommand record" -s o -l output -d 'A folder for frame_00000.png, ... or a video file (.mp4, .webm, .mkv, .mov, .gif)' -r -F
complete -c relief -n "__fish_relief_using_subcommand record" -l fps -d 'Frames per second' -r
complete -c relief -n "__fish_relief_using_subcommand record" -l duration -d 'Seconds to record (default: until the timeline ends)' -r
complete -c relief -n "__fish_relief_using_subcommand record" -l size -d 'Frame size in pixels (default: the script\'s size(), else 900x600)' -r
complete -c relief -n "__fish_relief_using_subcommand record" -l keys -d 'Key presses applied in order, e.g. "f f g PAGEUP" (the window\'s key names)' -r
complete -c relief -n "__fish_relief_using_subcommand record" -l set -d 'Set a scene property, e.g. --set z_scale=2 (repeatable)' -r
complete -c relief -n "__fish_relief_using_subcommand record" -l time -d 'Scene time in seconds (runs the animation when it is unpaused)' -r
complete -c relief -n "__fish_relief_using_subcommand record" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand record" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand test" -l junit -d 'Also write the results as JUnit XML to FILE' -r -F
complete -c relief -n "__fish_relief_using_subcommand test" -l shard -d 'Run the K-th of N disjoint slices of the scripts, ordered by path (a CI matrix)' -r
complete -c relief -n "__fish_relief_using_subcommand test" -l report -d 'Also write a self-contained HTML report (index.html and its images) into DIR' -r -F
complete -c relief -n "__fish_relief_using_subcommand test" -l grades -d 'Also write the points per workspace and requirement: FILE.csv (a gradebook\'s import) or FILE.json (Gradescope\'s results.json, one per workspace); repeatable' -r -F
complete -c relief -n "__fish_relief_using_subcommand test" -l timeout -d 'Fail a script still running after S seconds (default 120). Given, or with several --root, each workspace runs in child processes' -r
complete -c relief -n "__fish_relief_using_subcommand test" -l memory -d 'Kill a workspace\'s child over MB megabytes resident (default 2048; Linux, macOS)' -r
complete -c relief -n "__fish_relief_using_subcommand test" -l jobs -d 'Isolated workspaces run N side by side (default 2, or 1 on a one-core machine)' -r
complete -c relief -n "__fish_relief_using_subcommand test" -l out-dir -d 'Where failure images go (a grading run\'s child)' -r -F
complete -c relief -n "__fish_relief_using_subcommand test" -l lab -d 'Grade with this lab\'s reference (a built-in lab\'s name or a lab folder), each requirement on its own code; default: the lab each workspace\'s lab.toml names' -r
complete -c relief -n "__fish_relief_using_subcommand test" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand test" -l bless -d 'Write the goldens (new or differing) instead of failing'
complete -c relief -n "__fish_relief_using_subcommand test" -l child -d 'A grading run\'s child: steps as JSON lines on stdout'
complete -c relief -n "__fish_relief_using_subcommand test" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand transpile" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand transpile" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand check" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand check" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand init" -l lab -d 'A student\'s starter instead of the finished lab: the parts the lab asks for are cut out, each left as a stub that compiles between `// TODO E3: …` and `// END E3`. A built-in lab (tp6, tess) or a lab folder' -r
complete -c relief -n "__fish_relief_using_subcommand init" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand init" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand lab; and not __fish_seen_subcommand_from export check help" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand lab; and not __fish_seen_subcommand_from export check help" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand lab; and not __fish_seen_subcommand_from export check help" -f -a "export" -d 'Write a lab (a built-in one\'s name, or a folder) as a lab folder: lab.toml, reference/, checks/; mark your own reference in it'
complete -c relief -n "__fish_relief_using_subcommand lab; and not __fish_seen_subcommand_from export check help" -f -a "check" -d 'Prove a lab: its marks and checks agree, the reference earns full marks, the starter loses exactly the parts it cuts, and each part\'s mutants are killed by its own checks'
complete -c relief -n "__fish_relief_using_subcommand lab; and not __fish_seen_subcommand_from export check help" -f -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from export" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from export" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from check" -l max-mutants -d 'At most N mutants of each marked part, spread over the kinds of mutation' -r
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from check" -l jobs -d 'Mutants graded N side by side, each in a child process (default 2, or 1 on a one-core machine)' -r
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from check" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from check" -l json -d 'Print the result as JSON (for CI) instead of the table'
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from check" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from help" -f -a "export" -d 'Write a lab (a built-in one\'s name, or a folder) as a lab folder: lab.toml, reference/, checks/; mark your own reference in it'
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from help" -f -a "check" -d 'Prove a lab: its marks and checks agree, the reference earns full marks, the starter loses exactly the parts it cuts, and each part\'s mutants are killed by its own checks'
complete -c relief -n "__fish_relief_using_subcommand lab; and __fish_seen_subcommand_from help" -f -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c relief -n "__fish_relief_using_subcommand completions" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand completions" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand man" -l root -d 'The workspace folder (shaders/, scripts/, textures/); default: the current directory. `relief test` takes several, to run the same tests against each (grading)' -r -F
complete -c relief -n "__fish_relief_using_subcommand man" -s h -l help -d 'Print help'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "shot" -d 'Render one frame headless to a PNG (or, with --aov position|normal, a float32 EXR)'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "record" -d 'Render a script\'s timeline headless, with a fixed timestep, to numbered PNGs in DIR or to a video (OUT.mp4, OUT.webm: needs ffmpeg)'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "test" -d 'Run test scripts headless: compare each screenshot(name) with golden/<script>/<name>.png beside the script and check every assert (exit 1 on failure)'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "transpile" -d 'Print the GLSL that relief generates from a script\'s surfaces'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "check" -d 'Compile every shader program headless and print all diagnostics (exit 1 on errors)'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "init" -d 'Write the default shaders/, scripts/ and textures/ into DIR to edit'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "lab" -d 'Labs as data: write a lab out as a folder, or prove a lab folder\'s checks'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "completions" -d 'Print the completions of relief\'s verbs and options for a shell, e.g. `relief completions bash > ~/.local/share/bash-completion/completions/relief`'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "man" -d 'Print relief\'s man page (roff), e.g. `relief man > relief.1`'
complete -c relief -n "__fish_relief_using_subcommand help; and not __fish_seen_subcommand_from shot record test transpile check init lab completions man help" -f -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c relief -n "__fish_relief_using_subcommand help; and __fish_seen_subcommand_from lab" -f -a "export" -d 'Write a lab (a built-in one\'s name, or a folder) as a lab folder: lab.toml, reference/, checks/; mark your own reference in it'
complete -c relief -n "__fish_relief_using_subcommand help; and __fish_seen_subcommand_from lab" -f -a "check" -d 'Prove a lab: its marks and checks agree, the reference earns full marks, the starter loses exactly the parts it cuts, and each part\'s mutants are killed by its own checks'
