// libFuzzer target: `wetcloth eval` input, through the app's own run_eval (apps/commands.cpp,
// compiled in unchanged) with std::cin reading the input and stdout captured. A first line
// "#set NAME=VALUE;NAME=VALUE" becomes --set options. Each input runs in float and in double.
// Findings: any crash or sanitizer report, an exception other than wc::Error, or an output
// value that is not finite (every accepted input is finite).
#include "apps/commands.h"
#include "engine/core/error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

namespace {

[[noreturn]] void finding(const std::string& what) {
    std::fprintf(stderr, "wetcloth_fuzz_eval: FINDING: %s\n", what.c_str());
    std::abort();
}

void run(const std::string& text, const std::vector<std::string>& set, const char* precision) {
    std::istringstream input(text);
    std::streambuf* saved_in = std::cin.rdbuf(input.rdbuf());
    std::cin.clear();
    char* buffer = nullptr;
    size_t length = 0;
    FILE* capture = ::open_memstream(&buffer, &length);
    FILE* saved_out = stdout;
    stdout = capture;
    wc::app::EvalOptions options;
    options.set = set;
    options.precision = precision;
    bool ok = true;
    try {
        wc::app::run_eval(options);
    } catch (const wc::Error& e) {
        ok = false;
        if (std::string(e.what()).find('\n') != std::string::npos)
            finding(std::string("error of several lines: ") + e.what());
    }
    std::fflush(capture);
    stdout = saved_out;
    std::cin.rdbuf(saved_in);
    std::string out(buffer ? buffer : "", length);
    std::fclose(capture);
    std::free(buffer);
    if (!ok) return;
    if (out.rfind("u,v,x,y,z,t,noise3,D,moving,static,w,M\n", 0) != 0) finding("output without the header");
    for (const char* bad : {"nan", "inf", "NAN", "INF"})
        if (out.find(bad) != std::string::npos)
            finding(std::string("non-finite output (") + precision + "): " + out.substr(0, 400));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<std::string> set;
    if (text.rfind("#set ", 0) == 0) {
        const size_t end = text.find('\n');
        const std::string line = text.substr(5, end == std::string::npos ? std::string::npos : end - 5);
        text = end == std::string::npos ? std::string() : text.substr(end + 1);
        std::string item;
        std::istringstream items(line);
        while (std::getline(items, item, ';'))
            if (!item.empty()) set.push_back(item);
    }
    run(text, set, "float");
    run(text, set, "double");
    return 0;
}
